"""The public API of certify is pinned, and each public name is what it claims to be."""

import inspect

import certify


def test_public_names_are_pinned() -> None:
    assert certify.__all__ == [
        "CertifyError", "CheckResult", "OutputError", "Plant", "SpecError", "Truth", "Verdict",
        "__version__", "check", "read_plant", "run_check", "simulate",
    ]
    assert issubclass(certify.SpecError, certify.CertifyError)
    assert issubclass(certify.SpecError, ValueError)
    assert inspect.isclass(certify.Plant) and hasattr(certify.Plant, "from_statespace")


def test_check_and_simulate_are_the_functions_despite_submodules() -> None:
    import certify.check as _submodule  # noqa: F401 - importing must not replace the function
    from certify.check import run_check

    assert inspect.isfunction(certify.check) and certify.check.__module__ == "certify.api.check"
    assert inspect.isfunction(certify.simulate)
    assert certify.run_check is run_check


def test_run_check_is_reachable_from_the_root() -> None:
    r = certify.run_check(certify.read_plant("examples/paper_theorem1_holds.json"))
    assert r.verdict is certify.Verdict.CERTIFIED
