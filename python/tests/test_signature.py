"""What help() and a user's first look show: a typed signature, a docstring, the version."""
import inspect
import pydoc

import bispec
from conftest import run_program


def test_measure_signature():
    parameters = inspect.signature(bispec.measure).parameters
    for name in ("positions", "box", "ngrid", "weights", "delta", "velocities", "velocity_units", "rsd_axis",
                 "mas", "interlace", "deconvolve", "dk", "kmin", "kmax", "shot_noise", "multipoles", "los",
                 "combinations", "redshift", "threads", "cache_dir", "bispectrum", "comm", "quiet"):
        assert name in parameters, name
    assert parameters["dk"].default == 3.0 and parameters["interlace"].default is False
    assert parameters["bispectrum"].default is True and parameters["bispectrum"].annotation is bool
    assert parameters["box"].annotation is not inspect.Parameter.empty
    text = pydoc.render_doc(bispec.measure, renderer=pydoc.plaintext)
    assert "rsd_axis: Union[str, int, NoneType] = None" in text or "rsd_axis: Union[str, int, None] = None" in text
    assert "Pylians" in text


def test_slab_layout_signature():
    layout = inspect.signature(bispec.slab_layout)
    assert list(layout.parameters) == ["ngrid", "comm"] and layout.parameters["ngrid"].annotation is int
    assert layout.parameters["comm"].default is None and layout.return_annotation is bispec.SlabLayout
    assert "first_plane" in pydoc.render_doc(bispec.slab_layout, renderer=pydoc.plaintext)
    for name in ("slab_layout", "SlabLayout"):
        assert name in bispec.__all__


def test_paint_signature():
    parameters = inspect.signature(bispec.paint).parameters
    assert list(parameters)[:6] == ["positions", "box", "ngrid", "mas", "interlace", "weights"]
    assert parameters["mas"].default == "cic" and parameters["interlace"].default is False
    assert parameters["weights"].default is None and parameters["comm"].default is None
    assert parameters["box"].annotation is float and parameters["ngrid"].annotation is int
    assert inspect.signature(bispec.paint).return_annotation is bispec.Mesh
    text = pydoc.render_doc(bispec.paint, renderer=pydoc.plaintext)
    assert "interlace: bool = False" in text and "measure(mesh=" in text
    assert "mesh" in inspect.signature(bispec.measure).parameters
    assert "delta_interlaced" in pydoc.render_doc(bispec.Mesh, renderer=pydoc.plaintext)
    for name in ("paint", "Mesh"):
        assert name in bispec.__all__


def test_version_is_the_programs(program):
    assert run_program(program, "--version").stdout.split() == ["bispec", bispec.__version__]
