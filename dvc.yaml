# The auvid pipeline. Outputs are `persist`ed so that a stage that fails (bad params, a malformed
# log) leaves the previous outputs in place: the scripts replace them only when they succeed.
stages:
  simulate:
    cmd: python stages/simulate.py data/raw
    deps:
      - stages/simulate.py
      - src/auvid/data/coarse.py
      - src/auvid/data/consistency.py
      - src/auvid/data/hsva.py
      - src/auvid/data/logformat.py
      - src/auvid/errors.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/faults.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/simulation.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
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
      - src/auvid/data/cleaning.py
      - src/auvid/data/coarse.py
      - src/auvid/data/consistency.py
      - src/auvid/data/hsva.py
      - src/auvid/data/logformat.py
      - src/auvid/data/profiles.py
      - src/auvid/errors.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/froude.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
    params:
      - prepare
    outs:
      - data/prepared:
          persist: true
      - reports/prepare/details.json:
          cache: false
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
      - src/auvid/data/profiles.py
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
    params:
      - prepare.profile
      - window
    outs:
      - data/windows:
          persist: true

  train_baseline:
    cmd: >-
      python stages/train_baseline.py data/windows data/windows/scaler.json
      models/baseline.pt reports/train_baseline
    deps:
      - stages/train_baseline.py
      - data/windows
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/onestep.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
      - src/auvid/tracking.py
    params:
      - seed
      - train
      - train_baseline
      - common.ridge_alpha
      - simulate.noise
      - prepare.source
      - prepare.dt
    outs:
      - models/baseline.pt:
          persist: true
      - reports/train_baseline/details.json:
          cache: false
          persist: true
      - reports/train_baseline/loss.csv:
          cache: false
          persist: true
    metrics:
      - reports/train_baseline/metrics.json:
          cache: false
          persist: true

  search:
    cmd: >-
      python stages/search.py data/windows data/windows/scaler.json data/prepared
      models/best.pt reports/search
    deps:
      - stages/search.py
      - data/windows
      - data/prepared
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/onestep.py
      - src/auvid/evaluation/score.py
      - src/auvid/evaluation/wholerun.py
      - src/auvid/hpo/qlearning.py
      - src/auvid/hpo/search.py
      - src/auvid/hpo/trialcache.py
      - src/auvid/hpo/trials.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
      - src/auvid/sources.py
      - src/auvid/tracking.py
    params:
      - seed
      - train
      - search
      - prepare.dt
      - common.horizons
      - common.ridge_alpha
      - graybox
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
      - reports/search/summary.json:
          cache: false
          persist: true
      - reports/search/episodes.csv:
          cache: false
          persist: true
      - reports/search/records.json:
          cache: false
          persist: true
    metrics:
      - reports/search/metrics.json:
          cache: false
          persist: true

  train_graybox:
    cmd: >-
      python stages/train_graybox.py data/windows data/prepared models/graybox.pt
      reports/train_graybox
    deps:
      - stages/train_graybox.py
      - data/windows
      - data/prepared
      - src/auvid/data/profiles.py
      - src/auvid/data/runs.py
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/onestep.py
      - src/auvid/evaluation/score.py
      - src/auvid/evaluation/trialfolds.py
      - src/auvid/evaluation/wholerun.py
      - src/auvid/evaluation/yawbalance.py
      - src/auvid/evaluation/zigzag.py
      - src/auvid/hpo/grayboxgrid.py
      - src/auvid/hpo/hpobench.py
      - src/auvid/hpo/qlearning.py
      - src/auvid/hpo/trialcache.py
      - src/auvid/hpo/trials.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/deadreckoning.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/refine.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/implied.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
      - src/auvid/sources.py
      - src/auvid/tracking.py
    params:
      - seed
      - graybox
      - search.space.graybox
      - common
      - prepare.dt
      - prepare.source
    outs:
      - models/graybox.pt:
          persist: true
      - reports/train_graybox/coefficients.csv:
          cache: false
          persist: true
      - reports/train_graybox/candidates.csv:
          cache: false
          persist: true
      - reports/train_graybox/observers.csv:
          cache: false
          persist: true
      - reports/train_graybox/details.json:
          cache: false
          persist: true
    metrics:
      - reports/train_graybox/metrics.json:
          cache: false
          persist: true

  train_hybrid:
    cmd: >-
      python stages/train_hybrid.py data/windows data/windows/scaler.json
      reports/search/best.json models/graybox.pt models/hybrid.pt reports/train_hybrid
    deps:
      - stages/train_hybrid.py
      - data/windows
      - models/graybox.pt
      - reports/search/best.json
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/onestep.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
      - src/auvid/tracking.py
    params:
      - seed
      - train
      - hybrid
      - common.ridge_alpha
      - prepare.dt
    outs:
      - models/hybrid.pt:
          persist: true
      - reports/train_hybrid/details.json:
          cache: false
          persist: true
      - reports/train_hybrid/loss.csv:
          cache: false
          persist: true
    metrics:
      - reports/train_hybrid/metrics.json:
          cache: false
          persist: true

  evaluate:
    cmd: >-
      python stages/evaluate.py data/windows data/prepared reports/evaluate
    deps:
      - stages/evaluate.py
      - data/windows
      - data/prepared
      - models/baseline.pt
      - models/best.pt
      - models/hybrid.pt
      - models/graybox.pt
      - src/auvid/data/profiles.py
      - src/auvid/data/runs.py
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/limit.py
      - src/auvid/evaluation/manoeuvres.py
      - src/auvid/evaluation/methods.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/score.py
      - src/auvid/evaluation/trialruns.py
      - src/auvid/evaluation/wholerun.py
      - src/auvid/evaluation/yawbalance.py
      - src/auvid/evaluation/zigzag.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/deadreckoning.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/batch.py
      - src/auvid/physics/froude.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/simulation.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
    params:
      - common
      - evaluate
      - prepare.dt
      - prepare.source
      - simulate.substeps
    outs:
      - reports/evaluate/details.json:
          cache: false
          persist: true
      - reports/evaluate/series.csv:
          cache: false
          persist: true
      - reports/evaluate/trajectories.csv:
          cache: false
          persist: true
      - reports/evaluate/multistep.csv:
          cache: false
          persist: true
      - reports/evaluate/position_error_test.csv:
          cache: false
          persist: true
      - reports/evaluate/whole_run.csv:
          cache: false
          persist: true
      - reports/evaluate/whole_run_paths.csv:
          cache: false
          persist: true
    metrics:
      - reports/evaluate/metrics.json:
          cache: false
          persist: true

  compare:
    cmd: python stages/compare.py data/windows data/prepared reports/compare
    deps:
      - stages/compare.py
      - data/windows
      - data/prepared
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/score.py
      - src/auvid/evaluation/wholerun.py
      - src/auvid/models/base.py
      - src/auvid/models/deadreckoning.py
      - src/auvid/models/network.py
      - src/auvid/models/rollout.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
    params:
      - prepare.dt
      - common.horizons
    outs:
      - reports/compare/details.json:
          cache: false
          persist: true
      - reports/compare/series.csv:
          cache: false
          persist: true
      - reports/compare/trajectories.csv:
          cache: false
          persist: true
      - reports/compare/multistep.csv:
          cache: false
          persist: true
      - reports/compare/position_error_test.csv:
          cache: false
          persist: true
      - reports/compare/whole_run.csv:
          cache: false
          persist: true
      - reports/compare/whole_run_paths.csv:
          cache: false
          persist: true
    metrics:
      - reports/compare/metrics.json:
          cache: false
          persist: true

  monitor:
    cmd: >-
      python stages/monitor.py data/raw data/windows data/prepared models/reidentified.pt
      reports/monitor
    deps:
      - stages/monitor.py
      - data/raw
      - data/external
      - data/windows
      - data/prepared
      - models/hybrid.pt
      - models/best.pt
      - models/graybox.pt
      - src/auvid/data/cleaning.py
      - src/auvid/data/coarse.py
      - src/auvid/data/consistency.py
      - src/auvid/data/hsva.py
      - src/auvid/data/logformat.py
      - src/auvid/data/profiles.py
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/monitor/detection.py
      - src/auvid/monitor/online.py
      - src/auvid/monitor/receiver.py
      - src/auvid/monitor/scoring.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/schema.py
      - src/auvid/tracking.py
    params:
      - seed
      - evaluate.methods
      - prepare
      - monitor
    outs:
      - models/reidentified.pt:
          persist: true
      - reports/monitor/checks.csv:
          cache: false
          persist: true
      - reports/monitor/events.csv:
          cache: false
          persist: true
      - reports/monitor/details.json:
          cache: false
          persist: true
    metrics:
      - reports/monitor/metrics.json:
          cache: false
          persist: true

  report:
    cmd: >-
      python stages/report.py reports reports/REPORT.md reports/figures benchmarks/hpo
      benchmarks/monitor_detection
    deps:
      - stages/report.py
      - benchmarks/hpo/repeats.csv
      - benchmarks/hpo/spread.csv
      - benchmarks/hpo/summary.csv
      - benchmarks/monitor_detection/choice.json
      - benchmarks/monitor_detection/summary.csv
      - reports/prepare/metrics.json
      - reports/search/best.json
      - reports/train_baseline/loss.csv
      - reports/train_baseline/details.json
      - reports/search/episodes.csv
      - reports/search/losses.csv
      - reports/search/summary.json
      - reports/train_hybrid/details.json
      - reports/train_graybox/details.json
      - reports/train_graybox/coefficients.csv
      - reports/train_graybox/candidates.csv
      - reports/evaluate/details.json
      - reports/evaluate/multistep.csv
      - reports/evaluate/series.csv
      - reports/evaluate/trajectories.csv
      - reports/evaluate/whole_run.csv
      - reports/evaluate/whole_run_paths.csv
      - reports/compare/details.json
      - reports/compare/multistep.csv
      - reports/compare/series.csv
      - reports/compare/trajectories.csv
      - reports/compare/whole_run.csv
      - reports/compare/whole_run_paths.csv
      - reports/monitor/checks.csv
      - reports/monitor/events.csv
      - reports/monitor/details.json
      - src/auvid/data/profiles.py
      - src/auvid/data/runs.py
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
      - src/auvid/evaluation/metrics.py
      - src/auvid/evaluation/onestep.py
      - src/auvid/evaluation/score.py
      - src/auvid/evaluation/trialfolds.py
      - src/auvid/evaluation/wholerun.py
      - src/auvid/evaluation/yawbalance.py
      - src/auvid/evaluation/zigzag.py
      - src/auvid/hpo/grayboxgrid.py
      - src/auvid/hpo/hpobench.py
      - src/auvid/hpo/qlearning.py
      - src/auvid/hpo/trialcache.py
      - src/auvid/hpo/trials.py
      - src/auvid/models/base.py
      - src/auvid/models/checkpoint.py
      - src/auvid/models/deadreckoning.py
      - src/auvid/models/device.py
      - src/auvid/models/families.py
      - src/auvid/models/fossen.py
      - src/auvid/models/graybox.py
      - src/auvid/models/hybrid.py
      - src/auvid/models/library.py
      - src/auvid/models/lstm.py
      - src/auvid/models/mmg.py
      - src/auvid/models/network.py
      - src/auvid/models/observer.py
      - src/auvid/models/ridge.py
      - src/auvid/models/rollout.py
      - src/auvid/models/sums.py
      - src/auvid/models/training.py
      - src/auvid/outputs.py
      - src/auvid/params.py
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/report/figures.py
      - src/auvid/report/manoeuvres.py
      - src/auvid/report/operating.py
      - src/auvid/report/reading.py
      - src/auvid/report/sections.py
      - src/auvid/report/splits.py
      - src/auvid/report/tables.py
      - src/auvid/report/wholerun.py
      - src/auvid/report/zigzag.py
      - src/auvid/schema.py
      - src/auvid/sources.py
      - src/auvid/tracking.py
    params:
      - seed
      - common
      - simulate
      - prepare
      - window
      - train
      - train_baseline
      - search
      - hybrid
      - graybox
      - evaluate
      - monitor
      - report
      - table
    outs:
      - reports/REPORT.md:
          cache: false
          persist: true
      - reports/figures:
          cache: false
          persist: true

# Each plot once, here; the files are the stages' ordinary outputs (a stage's `plots:` would draw
# its file a second time, with DVC's guess of the axes). `dvc plots show` draws them.
plots:
  - reports/train_baseline/loss.csv:
      title: Baseline LSTM loss per epoch (paper Fig. 7)
      x: epoch
      y: [train_loss, val_loss]
      x_label: epoch
      y_label: MSE of the normalised state changes
  - reports/search/episodes.csv:
      title: Best validation MSE so far, per episode (paper Table 4)
      x: episode
      y: val_mse
      x_label: episode
      y_label: validation MSE of the normalised state changes
  - reports/train_hybrid/loss.csv:
      title: Hybrid loss per epoch
      x: epoch
      y: [train_loss, val_loss]
      x_label: epoch
      y_label: loss (the hybrid's own units)
  # One curve per method; the rows of multistep.csv, of the test split, widened by evaluate and
  # compare (a DVC plot cannot filter rows).
  - position_error_recorded:
      title: Position error against horizon, test split, against the recorded states
      x: horizon
      y:
        reports/evaluate/position_error_test.csv:
          - unoptimized_recorded
          - optimized_recorded
          - hybrid_recorded
          - ridge_recorded
          - ridge_structured_recorded
        reports/compare/position_error_test.csv: dr_recorded
      x_label: horizon (steps of prepare.dt)
      y_label: position error (m)
  - position_error_truth:  # a simulated log only: a field log has no truth to score against
      title: Position error against horizon, test split, against the simulator's truth
      x: horizon
      y:
        reports/evaluate/position_error_test.csv:
          - unoptimized_truth
          - optimized_truth
          - hybrid_truth
          - ridge_truth
          - ridge_structured_truth
        reports/compare/position_error_test.csv: dr_truth
      x_label: horizon (steps of prepare.dt)
      y_label: position error (m)
  - reports/monitor/checks.csv:
      title: Monitor score against log time (alarm above monitor.sigma)
      x: t
      y: [score, score_never_retrained]
      x_label: log time (s)
      y_label: score (multiples of the model's validation error)
