"""The public API: every name ``pullin`` exports is documented, every public function has
numpydoc Parameters and Returns sections and type annotations, and the package ships
py.typed; the errors a user can catch are few (OrbitNotFound and ValueError subclasses)."""

import inspect
from pathlib import Path

import pytest

import pullin

FUNCTIONS = [n for n in pullin.__all__ if inspect.isfunction(getattr(pullin, n))]
CLASSES = [n for n in pullin.__all__ if inspect.isclass(getattr(pullin, n))]


def test_the_index_lists_every_public_name():
    doc = pullin.__doc__
    assert len(pullin.__all__) == len(set(pullin.__all__))
    missing = [n for n in pullin.__all__ if n not in doc]
    assert not missing, f"not in pullin's docstring index: {missing}"


@pytest.mark.parametrize("name", FUNCTIONS)
def test_public_functions_have_numpydoc_sections_and_annotations(name):
    func = getattr(pullin, name)
    doc = inspect.getdoc(func) or ""
    for section in ("Parameters\n----------", "Returns\n-------"):
        assert section in doc, f"{name}: no {section.splitlines()[0]} section"
    signature = inspect.signature(func)
    assert signature.return_annotation is not inspect.Signature.empty, f"{name}: no return type"
    for p in signature.parameters.values():
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) or p.name in ("x0", "v0", "x", "v", "guess"):
            continue  # array_like inputs are documented, not annotated
        assert p.annotation is not inspect.Parameter.empty, f"{name}({p.name}): no annotation"


@pytest.mark.parametrize("name", CLASSES)
def test_public_classes_are_documented(name):
    assert len(inspect.getdoc(getattr(pullin, name)) or "") > 40, name


def test_py_typed_ships():
    assert (Path(pullin.__file__).parent / "py.typed").is_file()


def test_the_errors_a_user_can_catch():
    """Bad input is a ValueError (or TypeError) naming the parameter; an orbit asked for that
    cannot be found is OrbitNotFound; a GPU backend that cannot run is CudaUnavailable."""
    assert issubclass(pullin.OrbitNotFound, RuntimeError)
    assert issubclass(pullin.CudaUnavailable, RuntimeError)
    from pullin.paper.notebook import ParameterError, PremiseError

    assert issubclass(ParameterError, ValueError) and issubclass(PremiseError, ParameterError)
