"""Report escaping: user text prints as text in Markdown and LaTeX; numbers are not escaped."""

from __future__ import annotations

import re

from hypothesis import given
from hypothesis import strategies as st

from certify.report.escape import Trusted, md_code, md_prose, md_text, tex_text

HOSTILE = [r"\input{/etc/passwd}", "^^5cinput{/etc/passwd}", r"\write18{rm -rf ~}",
           "`$(rm -rf /)`", "<script>alert(1)</script>", "a|b", "*bold*", "_x_", "%comment",
           "#", "&amp;", "[x](javascript:alert(1))", "~~s~~", "$x$", "\u202e\x00\n# H"]


def test_numbers_and_formulas_read_as_written_in_markdown() -> None:
    s = "Delta_P/M = 0.00683013 < 4.70921e-10 for (A, B), norm_A, 1 - 2 + 3."
    assert md_text(s) == s


def test_markdown_escapes_what_it_would_interpret() -> None:
    assert md_text("*a* `b` $c$ a|b <x> &amp; [l](u) ~s~") == (
        r"\*a\* \`b\` \$c\$ a\|b \<x> \&amp; [l\](u) \~s\~")
    assert md_prose("a|b") == "a|b"  # outside a table a pipe is text
    assert md_text("_lead and trail_") == r"\_lead and trail\_"
    assert md_text("line\nbreak") == "line break"


def test_markdown_code_span_cannot_be_closed_from_inside() -> None:
    out = md_code("a ``` b")
    fence = re.match(r"`+", out)
    assert fence is not None and len(fence.group(0)) == 4 and out.endswith("````")


@given(st.text(max_size=40))
def test_tex_text_leaves_no_active_character(s: str) -> None:
    out = tex_text(s)
    assert isinstance(out, Trusted)
    # Remove the commands the escaper emits; what is left must contain no TeX specials.
    rest = re.sub(r"\\(textbackslash|textasciicircum|textasciitilde|textless|textgreater|"
                  r"textbar|textquotesingle)\{\}|\\`\{\}|\\[{}$&#_%]|-\{\}|\{\\char34\}",
                  "", out)
    assert not set(rest) & set("\\{}$&#^_~%\n\r\t\x00")
    assert all(ord(c) < 127 or c in "–—‘’“”…°±×÷µ·§¶©®£" or (0xC0 <= ord(c) < 0x100
               and ord(c) not in (0xD0, 0xDE, 0xF0, 0xFE)) for c in rest)


def test_tex_hostile_strings_become_text_commands() -> None:
    assert tex_text(r"\input{/etc/passwd}") == r"\textbackslash{}input\{/etc/passwd\}"
    assert tex_text("^^5c") == r"\textasciicircum{}\textasciicircum{}5c"
    assert tex_text("\U0001F600") == "[U+1F600]"


@given(st.sampled_from(HOSTILE) | st.text(max_size=30))
def test_markdown_text_has_no_live_markup(s: str) -> None:
    out = md_text(s)
    assert "\n" not in out and "\r" not in out
    # every pipe, backtick, dollar and asterisk is escaped
    for ch in "|`$*":
        assert re.search(r"(?<!\\)(\\\\)*" + re.escape(ch), out) is None or \
            all(out[m.start() - 1] == "\\" for m in re.finditer(re.escape(ch), out))
