# The auvid pipeline. Outputs are `persist`ed so that a stage that fails (bad params, a malformed
# log) leaves the previous outputs in place: the scripts replace them only when they succeed.
stages:
  simulate:
    cmd: python stages/simulate.py data/raw
    deps:
      - stages/simulate.py
      - src/auvid/errors.py
      - src/auvid/faults.py
      - src/auvid/kinematics.py
      - src/auvid/logformat.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/simulation.py
      - src/auvid/vehicle.py
    params:
      - seed
      - simulate
    outs:
      - data/raw:
          persist: true

  prepare:
    cmd: python stages/prepare.py data/raw data/prepared reports/prepare/metrics.json
    deps:
      - stages/prepare.py
      - data/raw
      - data/external
      - src/auvid/cleaning.py
      - src/auvid/errors.py
      - src/auvid/kinematics.py
      - src/auvid/logformat.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/scaling.py
      - src/auvid/vehicle.py
      - src/auvid/windowing.py
    params:
      - prepare
      - window.n_train
      - search.space.time_step
    outs:
      - data/prepared:
          persist: true
    metrics:
      - reports/prepare/metrics.json:
          cache: false
          persist: true

  window:
    cmd: python stages/window.py data/prepared data/windows
    deps:
      - stages/window.py
      - data/prepared
      - src/auvid/errors.py
      - src/auvid/kinematics.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/scaling.py
      - src/auvid/vehicle.py
      - src/auvid/windowing.py
    params:
      - window
      - search.space.time_step
    outs:
      - data/windows:
          persist: true

  train_baseline:
    cmd: >-
      python stages/train_baseline.py data/windows data/prepared/scaler.json
      models/baseline.pt reports/train_baseline
    deps:
      - stages/train_baseline.py
      - data/windows
      - data/prepared/scaler.json
      - src/auvid/errors.py
      - src/auvid/kinematics.py
      - src/auvid/metrics.py
      - src/auvid/model.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/reference.py
      - src/auvid/scaling.py
      - src/auvid/tracking.py
      - src/auvid/training.py
      - src/auvid/vehicle.py
      - src/auvid/windowing.py
    params:
      - seed
      - train
      - train_baseline
      - search.space
      - simulate.noise
      - prepare.source
    outs:
      - models/baseline.pt:
          persist: true
    metrics:
      - reports/train_baseline/metrics.json:
          cache: false
          persist: true
    plots:
      - reports/train_baseline/loss.csv:
          cache: false
          persist: true

  search:
    cmd: >-
      python stages/search.py data/windows data/prepared/scaler.json
      models/best.pt reports/search
    deps:
      - stages/search.py
      - data/windows
      - data/prepared/scaler.json
      - src/auvid/errors.py
      - src/auvid/kinematics.py
      - src/auvid/metrics.py
      - src/auvid/model.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/qlearning.py
      - src/auvid/scaling.py
      - src/auvid/search.py
      - src/auvid/tracking.py
      - src/auvid/training.py
      - src/auvid/trialcache.py
      - src/auvid/vehicle.py
      - src/auvid/windowing.py
    params:
      - seed
      - train
      - search
    outs:
      - models/best.pt:
          persist: true
      - reports/search/trials.csv:
          cache: false
          persist: true
      - reports/search/losses.csv:
          cache: false
          persist: true
      - reports/search/q_table.csv:
          cache: false
          persist: true
      - reports/search/best.json:
          cache: false
          persist: true
    metrics:
      - reports/search/metrics.json:
          cache: false
          persist: true
    plots:
      - reports/search/episodes.csv:
          cache: false
          persist: true

plots:
  - reports/train_baseline/loss.csv:
      x: epoch
      y: [train_loss, val_loss]
      title: Baseline LSTM loss (paper Fig. 7)
  - reports/search/episodes.csv:
      x: episode
      y: val_mse
      title: Best validation MSE so far, per episode (paper Table 4)
