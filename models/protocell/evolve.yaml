# The paper's genetic algorithm (Uppington et al. 2023, §3.3; PROTOCELL-MODEL.md "Evolution").
#   cpm evolve --out out/evo   (this setting is packaged with cpm; `cpm evolve --print-config > evolve.yaml`
#   writes it out to edit, then `cpm evolve evolve.yaml --out out/evo`)
seed: 1
population: 32
survivors: 6            # the best 6 go on unchanged
children: 13            # uniform crossover of two distinct parents drawn from the survivors
random: 13              # the worst 13 replaced by new random genomes
mutation: 0.01          # per gene of non-survivors, to a different code
generations: 50
side: 5                 # 5x5 genome
codes: [0, 3, 4, 5]     # no cell, passive, early, late
proportions: [0.25, 0.25, 0.25, 0.25]   # of codes in random genomes
align: none             # none | direction | overlap: rotate the second parent before crossover
survivor_fitness: reevaluate   # reevaluate (new seeds each generation, as the authors) | keep
fitness: simulation     # simulation | stub (tests) | module:function
evaluation:
  runs: 4               # K
  cycles: 10            # T
  layout: cartesian
  scale: 1
  zone: 400
  zones_per_lattice: 1
  cc3d_version: null    # the project's 4.2.4 semantics
  sampler: boundary
