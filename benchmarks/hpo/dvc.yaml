# The exhaustive table of the search grid, outside the default pipeline:
#   dvc repro benchmarks/hpo/dvc.yaml
# (it first brings data/windows up to date through the main dvc.yaml). Hours on 2 cores; on a
# Ray cluster set RAY_ADDRESS (README "Is the search worth it?").
stages:
  table:
    wdir: ../..
    cmd: python benchmarks/hpo/table.py data/windows data/windows/scaler.json benchmarks/hpo/table.csv
    deps:
      - benchmarks/hpo/table.py
      - data/windows
      - src/auvid/errors.py
      - src/auvid/families.py
      - src/auvid/hybrid.py
      - src/auvid/kinematics.py
      - src/auvid/metrics.py
      - src/auvid/model.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/qlearning.py
      - src/auvid/reference.py
      - src/auvid/rollout.py
      - src/auvid/scaling.py
      - src/auvid/search.py
      - src/auvid/sources.py
      - src/auvid/table.py
      - src/auvid/tracking.py
      - src/auvid/training.py
      - src/auvid/trialcache.py
      - src/auvid/vehicle.py
      - src/auvid/windowing.py
    params:
      - prepare.dt
      - train
      - search.space
      - table
    outs:
      - benchmarks/hpo/table.csv:
          cache: false
          persist: true
