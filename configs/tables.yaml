# Paper tables on the synthetic benchmark.
#   python eval/tables.py -m dataset=classrooms,offices,labs method=paper,floorplane inputs=oracle,model
#   python eval/tables.py stage=render          # results/tables.md (+ the README's results section)
# Add `hydra/launcher=local` for parallel jobs (joblib) or `hydra/launcher=slurm` on a cluster.
defaults:
  - _self_

stage: plans            # plans: run one setting and write results/runs/plans/<tag>.json; render
dataset: offices       # the paper's dataset = synthetic preset: classrooms | offices | labs
method: floorplane      # floorplane (ours) | paper
inputs: oracle          # oracle (the capture's files) | model (bundled networks)
doors: null             # door boxes: oracle | model | none; null: as `inputs`
device: null            # device profile ("Pixel 2 XL", "Samsung Galaxy A50"); null: seeded draw
pose_noise: true
clutter: null           # none | light | heavy; null: the preset's default
l_shaped: null          # probability of L-shaped (six-corner) rooms; null: none (the presets')
floors: 5
seed: 900000            # benchmark floors use seeds >= 900000 (training floors never do)
width: 320            # the synthetic training sets and the samples are 320x240
height: 240
options: {}             # griha.pipeline.PlanOptions overrides, e.g. {local: false}
cache_dir: ${oc.env:GRIHA_BENCH_CACHE,data/generated/bench}
results_dir: results
update_readme: true

hydra:
  job:
    chdir: false
  run:
    dir: outputs/tables/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/tables/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
