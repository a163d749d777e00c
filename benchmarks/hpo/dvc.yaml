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
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/onestep.py
      - src/auvid/hpo/qlearning.py
      - src/auvid/hpo/table.py
      - src/auvid/hpo/trialcache.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/lstm.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/vehicle.py
      - src/auvid/sources.py
      - src/auvid/tracking.py
    params:
      - prepare.dt
      - train
      - search.space.lstm
      - table
    outs:
      - benchmarks/hpo/table.csv:
          cache: false
          persist: true
