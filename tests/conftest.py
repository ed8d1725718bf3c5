import numpy as np
import pytest


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False, help="run tests marked slow")
    parser.addoption("--cluster", action="store_true", default=False,
                     help="run tests marked cluster (make test-cluster: a one-node SLURM cluster)")


# The tiers (markers; `make test` runs them all, `make test-unit` the first in under a minute):
#   unit      the parts alone: kernels, neighbours, operators, the SIMSAND point update, input
#             checking, the extrapolation; seconds each
#   physics   whole simulations checked against the physics (walls, bases, collapses, energy,
#             threads, restarts)
#   workflow  the Snakemake pipeline, the figures and the notebook
# A module's tier is set here; a test may carry another tier's marker itself.
TIERS = {
    "unit": ("test_kernels", "test_neighbours", "test_operators", "test_config_errors", "test_bad_input",
             "test_simsand", "test_richardson", "test_models", "test_paper_claims"),
    "physics": ("test_base", "test_coulomb_wall", "test_conservation", "test_elastic_physics", "test_extremes",
                "test_faults", "test_neighbour_skin", "test_scenes", "test_custom_scenes", "test_threads", "test_api"),
    "workflow": ("test_workflow", "test_figures", "test_cluster"),
}
TIER_OF = {module: tier for tier, modules in TIERS.items() for module in modules}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if not any(tier in item.keywords for tier in TIERS):
            module = item.module.__name__.rsplit(".", 1)[-1]
            item.add_marker(getattr(pytest.mark, TIER_OF.get(module, "physics")))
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
