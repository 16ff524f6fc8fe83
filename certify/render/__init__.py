"""Human-readable renderings of a CheckResult (text, Markdown); user text is always escaped."""
