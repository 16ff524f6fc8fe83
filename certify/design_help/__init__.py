"""From a verdict to a design: practicality notes, advice on every lever, the "auto" tau.

Everything in this package is a float *estimate* (labelled so wherever it is printed); it never
changes a verdict.  :mod:`.notes` says what a certified (or failed) design means in practice,
:mod:`.levers` says what to change and by how much, :mod:`.gains` computes alternative gains K,
:mod:`.tau` chooses ``"tau": "auto"``.
"""
