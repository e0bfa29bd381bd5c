"""Protocell morphologies (Uppington et al. 2023): genomes, replicate runs and the paper's metrics.

    from cpm.protocell import evaluate, Genome
    ev = evaluate("5350305554554405444054044", runs=4, cycles=10, seed=1)
    ev.F, ev.D_um, ev.sigma_deg

* :mod:`cpm.protocell.genome` — genome strings (codes 0/3/4/5, letters N/P/E/L), named
  genomes (models/protocell/genomes.yaml), layouts, scaling, zones, the PIF;
* :mod:`cpm.protocell.metrics` — D, σ (plain and circular), F (Eq. 6), bootstrap CIs;
* :mod:`cpm.protocell.replicates` — :func:`evaluate` / :func:`evaluate_many`: K runs of T
  cycles over processes, seeds derived from one master seed;
* :mod:`cpm.protocell.fastpath` — the steppables' vectorised bodies on cpm's arrays;
* :mod:`cpm.protocell.figures` — the paper's Fig. 4 and Fig. 11 styles.
"""
from .genome import Genome, GenomeError, build_layout, named_genomes, parse_genome, resolve_genome
from .metrics import Metrics, bootstrap_ci, summarize
from .replicates import Evaluation, RunResult, RunTask, evaluate, evaluate_many, run_task, steps_for_cycles

__all__ = ["Genome", "GenomeError", "build_layout", "named_genomes", "parse_genome", "resolve_genome", "Metrics",
           "bootstrap_ci", "summarize", "Evaluation", "RunResult", "RunTask", "evaluate", "evaluate_many", "run_task",
           "steps_for_cycles"]
