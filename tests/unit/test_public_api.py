"""The public API of certify is pinned (STYLE.md habit 10)."""

import certify


def test_public_names_are_pinned() -> None:
    assert certify.__all__ == [
        "CertifyError", "CheckResult", "OutputError", "Plant", "SpecError", "Truth", "Verdict",
        "__version__", "read_plant", "run_check",
    ]
    for name in certify.__all__:
        assert getattr(certify, name) is not None, name


def test_run_check_is_reachable_from_the_root() -> None:
    r = certify.run_check(certify.read_plant("examples/paper_theorem1_holds.json"))
    assert r.verdict is certify.Verdict.CERTIFIED
