# The example projects that ship with cpm (`cpm examples` lists them, `cpm examples --copy NAME DIR`
# copies one to DIR/NAME).  Per project: its main file (relative to its folder), one line saying
# what it shows, and the other example folders it uses (copied beside it).  A folder of models/
# not listed here is still listed and copied, with its main file found by its extension.
cellsort:
  main: cellsort.xml
  description: "Cell sorting (Graner & Glazier): two cell types with differential adhesion sort out (CC3DML only)"
cellsort_python:
  main: cellsort_python.cc3d
  description: "Cell sorting driven from Python: the XML built with ElementCC3D, cells made by a steppable"
cellsort_specs:
  main: cellsort_specs.cc3d
  description: "Cell sorting from CompuCell3D's Python core specifications (no XML), steered half way"
fpp_targets:
  main: fpp_targets.cc3d
  description: "Per-cell volume targets and FocalPointPlasticity links changed over time by steppables"
mitosis:
  main: mitosis.cc3d
  description: "A growing colony: cells grow and divide past 50 pixels (MitosisSteppableBase)"
protocell:
  main: protocell.cc3d
  description: "The contractile protocell of Uppington et al. 2023 (genomes.yaml, evolve.yaml: cpm measure, cpm evolve)"
batch:
  main: batch_cellsort.py
  description: "A CC3DCaller batch script: cellsort_python at several temperatures (run with cpm exec)"
  uses: [cellsort_python]
