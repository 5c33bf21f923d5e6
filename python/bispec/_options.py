"""Keyword arguments as the command line's (name, value) option pairs."""


def option_pairs(options, refused, hint):
    """[(flag name, value text)] for keyword `options`: ``a_b`` becomes ``a-b``, booleans
    true/false, sequences comma lists; None is left out (the program's default). Names in `refused`
    raise ValueError (they name files, which have no meaning for arrays); the program's parser
    checks all others."""
    pairs = []
    for key, value in options.items():
        name = key.replace("_", "-")
        if name in refused:
            raise ValueError(f"{key}: not an option here; {hint}")
        if value is None:
            continue
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, (list, tuple)):
            text = ",".join(str(v) for v in value)
        else:
            text = str(value)
        pairs.append((name, text))
    return pairs
