"""Keyword arguments as the command line's (name, value) option pairs, and the options of
``bispec measure`` that inputs in memory cannot use."""
import difflib
import re

import numpy as np

from . import _bispec


def floating(array, name):
    """`array` as a C-ordered float32 or float64 numpy array (other numeric types as float64). A
    non-numeric array is passed on as it is: the module refuses it on every rank of the communicator
    together, so a bad array on one rank cannot leave the others waiting."""
    a = np.asarray(array)
    if a.dtype not in (np.float32, np.float64) and np.issubdtype(a.dtype, np.number):
        a = a.astype(np.float64)
    return np.ascontiguousarray(a)


def option_text(value):
    """A keyword's value as the command line's text: booleans true/false, sequences comma lists."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(str(v) for v in value)
    return str(value)


def option_pairs(options, refused, hint):
    """[(flag name, value text)] for keyword `options`: ``a_b`` becomes ``a-b``; None is left out
    (the program's default). Names in `refused` raise ValueError (they name files, which have no
    meaning for arrays); the program's parser checks all others."""
    pairs = []
    for key, value in options.items():
        name = key.replace("_", "-")
        if name in refused:
            raise ValueError(f"{key}: not an option here; {hint}")
        if value is None:
            continue
        pairs.append((name, option_text(value)))
    return pairs


def program_options():
    """The names of every `bispec measure` option (``mass-min``, ``input2``, ...), from the table
    the program's parser and its --help use."""
    return set(re.findall(r"^\s+--([a-z0-9-]+)", _bispec.measure_help(), flags=re.MULTILINE))


_TO_HDF5 = "write the result with Result.to_hdf5(path, overwrite=True) or Result.to_text(path)"
_NOT_A_FILE = "arrays are not files: pass the particles as positions= (in Mpc/h) or a mesh as delta="
_SELECT = "select the objects before passing them, e.g. positions=pos[mass >= M], weights=mass[mass >= M]"

# What to pass instead of each option of the program that names, selects or reads files.
FILE_OPTION_HINTS = {
    "input": _NOT_A_FILE + "; bispec.read(path) reads a result file",
    "format": _NOT_A_FILE,
    "dataset": _NOT_A_FILE,
    "columns": _NOT_A_FILE + " (weights= and velocities= for the other columns)",
    "config": "pass the options as keyword arguments (a dict of them as **options)",
    "length-unit": "pass positions= in Mpc/h (kpc/h times 1e-3)",
    "override-header": "arrays have no header: box= is the box",
    "ptype": "pass the positions of the particle types to measure (concatenated, with their masses as weights=)",
    "catalog": "pass the objects' positions= (and their masses as weights=)",
    "weight": "pass weights= (leave it out for equal weights)",
    "mass-min": _SELECT,
    "mass-max": _SELECT,
    "chunk-particles": "arrays are in memory already (it sizes the chunks a snapshot file is read in)",
    "output": _TO_HDF5,
    "text": _TO_HDF5,
    "overwrite": _TO_HDF5,
    "shapes": "write the result with Result.to_hdf5(path) and run `bispec shapes --input path` on it",
    "no-deconvolve": "pass deconvolve=False",
    "no-bispectrum": "pass bispectrum=False (the power spectra alone)",
}

# Per-field settings that arrays take as lists, one value per field (mas=["tsc", "cic"]).
PER_FIELD = ("mas", "interlace", "shot-noise")


def refusal(key, parameters):
    """The exception for keyword `key` that measure() has no parameter for: ValueError saying what
    to pass instead for an option of the program, TypeError for any other name."""
    name = key.replace("_", "-")
    known = program_options()
    if name in known:
        numbered = re.fullmatch(r"([a-z-]+?)([23])", name)
        if name in ("input2", "input3"):
            return ValueError(f"{key}: arrays are not files; for cross-spectra pass every field at once, "
                              "positions=[pA, pB] (or delta=[dA, dB]), with combinations= if not every one")
        if numbered and numbered.group(1) in PER_FIELD:
            base = numbered.group(1).replace("-", "_")
            return ValueError(f"{key}: a setting of another field; pass {base}= one value per field, "
                              f"{base}=[value_A, value_B], with positions=[pA, pB] (or delta=[dA, dB])")
        if numbered:
            base = numbered.group(1)
            return ValueError(f"{key}: {FILE_OPTION_HINTS.get(base) or _NOT_A_FILE}")
        if FILE_OPTION_HINTS.get(name):
            return ValueError(f"{key}: {FILE_OPTION_HINTS[name]}")
        return ValueError(f"{key}: not an option of bispec.measure; see help(bispec.measure)")
    close = difflib.get_close_matches(key, parameters, n=1)
    return TypeError(f"measure() got an unexpected keyword argument '{key}'"
                     + (f"; did you mean {close[0]}?" if close else ""))
