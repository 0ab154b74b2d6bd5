"""The error of bad user input, apart from the vocabulary: it needs no library, so a process
that only reports one (a DVC stage skipping a trial, `pipeline.errors`) loads nothing else."""


class InputError(ValueError):
    """Bad user input (file or config value): reported as one line, exit status 2."""
