"""The reference study's code: what compares a study with Yin et al. (2018) and Lube et al. (2005).

The Lube laws (:mod:`.lube`) and a study's deviation from them (:mod:`.deviation`), the paper's
claims judged on a study (:mod:`.claims`), the paper's figures (:mod:`.figures`), the expected
error of a single spacing (:mod:`.accuracy`) and the speed-accuracy table of a convergence study
(:mod:`.convergence`). The generic path (config, resolve, simulation, runner, record) does not
import it; a study attaches its results to the records and to collapse.nc.
"""
