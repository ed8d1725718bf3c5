import numpy as np
import pytest


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False, help="run tests marked slow")
    parser.addoption("--cluster", action="store_true", default=False,
                     help="run tests marked cluster (make test-cluster: a one-node SLURM cluster)")


# The tiers (markers; `make test` runs them all, `make test-unit` the first in under a minute; a
# test that carries another tier's marker itself is left out of `make test-unit`):
#   unit      the parts alone: kernels, neighbours, operators, the SIMSAND point update, input
#             checking, the extrapolation; seconds each
#   physics   whole simulations checked against the physics (walls, bases, collapses, energy,
#             threads, restarts)
#   workflow  the Snakemake pipeline, the figures, the notebook and the cluster
# Each test module declares its own (`pytestmark = pytest.mark.<tier>`); a module without one is
# refused at collection, so that a new module cannot land in a tier by default.
TIERS = ("unit", "physics", "workflow")


def pytest_collection_modifyitems(config, items):
    untiered = sorted({item.module.__name__ for item in items if not _module_tiers(item.module)})
    if untiered:
        raise pytest.UsageError(f"test modules without a tier: {', '.join(untiered)}; allowed: "
                                f"pytestmark = pytest.mark.<tier> with <tier> one of {', '.join(TIERS)} "
                                "(tests/conftest.py)")
    if not config.getoption("--cluster"):
        skip_cluster = pytest.mark.skip(reason="cluster: run with --cluster on a SLURM cluster (make test-cluster)")
        for item in items:
            if "cluster" in item.keywords:
                item.add_marker(skip_cluster)
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="slow: run with --runslow (make test-slow)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


def _module_tiers(module) -> set:
    marks = getattr(module, "pytestmark", [])
    marks = marks if isinstance(marks, list) else [marks]
    return {m.name for m in marks} & set(TIERS)


@pytest.fixture(autouse=True)
def _restore_thread_count():
    """A test may set the engine's thread count; the next one starts from the session's."""
    from sphsand import _core

    before = _core.max_threads()
    yield
    _core.set_num_threads(before)


@pytest.fixture
def rng():
    return np.random.default_rng(20181011)
