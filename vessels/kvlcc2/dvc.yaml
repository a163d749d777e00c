# The kvlcc2 runs through the pipeline's stages on vessels/kvlcc2/params.yaml:
#   dvc repro vessels/kvlcc2/dvc.yaml
# Written by `python tools/vessel_dvc.py kvlcc2` from dvc.yaml; run it again after
# editing either (README, "Your own vessel").
stages:
  prepare:
    wdir: ../..
    cmd: >-
      python stages/prepare.py data/raw data/kvlcc2/prepared
      reports/kvlcc2/prepare/metrics.json --params vessels/kvlcc2/params.yaml
    deps:
      - stages/prepare.py
      - data/external/kvlcc2_hsva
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
      - params.yaml:
          - prepare
      - vessels/kvlcc2/params.yaml:
          - prepare
    outs:
      - data/kvlcc2/prepared:
          persist: true
      - reports/kvlcc2/prepare/details.json:
          cache: false
          persist: true
    metrics:
      - reports/kvlcc2/prepare/metrics.json:
          cache: false
          persist: true

  window:
    wdir: ../..
    cmd: >-
      python stages/window.py data/kvlcc2/prepared data/kvlcc2/windows --params
      vessels/kvlcc2/params.yaml
    deps:
      - stages/window.py
      - data/kvlcc2/prepared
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
      - params.yaml:
          - prepare.profile
          - window
      - vessels/kvlcc2/params.yaml:
          - prepare.profile
          - window
    outs:
      - data/kvlcc2/windows:
          persist: true

  train_baseline:
    wdir: ../..
    cmd: >-
      python stages/train_baseline.py data/kvlcc2/windows data/kvlcc2/windows/scaler.json
      models/kvlcc2/baseline.pt reports/kvlcc2/train_baseline --params
      vessels/kvlcc2/params.yaml
    deps:
      - stages/train_baseline.py
      - data/kvlcc2/windows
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
      - params.yaml:
          - seed
          - train
          - train_baseline
          - common.ridge_alpha
          - simulate.noise
          - prepare.source
          - prepare.dt
      - vessels/kvlcc2/params.yaml:
          - train
          - train_baseline
          - prepare.source
          - prepare.dt
    outs:
      - models/kvlcc2/baseline.pt:
          persist: true
      - reports/kvlcc2/train_baseline/details.json:
          cache: false
          persist: true
      - reports/kvlcc2/train_baseline/loss.csv:
          cache: false
          persist: true
    metrics:
      - reports/kvlcc2/train_baseline/metrics.json:
          cache: false
          persist: true

  search:
    wdir: ../..
    cmd: >-
      python stages/search.py data/kvlcc2/windows data/kvlcc2/windows/scaler.json
      data/kvlcc2/prepared models/kvlcc2/best.pt reports/kvlcc2/search --params
      vessels/kvlcc2/params.yaml
    deps:
      - stages/search.py
      - data/kvlcc2/windows
      - data/kvlcc2/prepared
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
      - params.yaml:
          - seed
          - train
          - search
          - prepare.dt
          - common.horizons
          - common.ridge_alpha
          - graybox
      - vessels/kvlcc2/params.yaml:
          - train
          - search
          - prepare.dt
          - graybox
    outs:
      - models/kvlcc2/best.pt:
          persist: true
      - reports/kvlcc2/search/trials.csv:
          cache: false
          persist: true
      - reports/kvlcc2/search/losses.csv:
          cache: false
          persist: true
      - reports/kvlcc2/search/q_table.csv:
          cache: false
          persist: true
      - reports/kvlcc2/search/best.json:
          cache: false
          persist: true
      - reports/kvlcc2/search/summary.json:
          cache: false
          persist: true
      - reports/kvlcc2/search/episodes.csv:
          cache: false
          persist: true
      - reports/kvlcc2/search/records.json:
          cache: false
          persist: true
    metrics:
      - reports/kvlcc2/search/metrics.json:
          cache: false
          persist: true

  train_graybox:
    wdir: ../..
    cmd: >-
      python stages/train_graybox.py data/kvlcc2/windows data/kvlcc2/prepared
      models/kvlcc2/graybox.pt reports/kvlcc2/train_graybox --params vessels/kvlcc2/params.yaml
    deps:
      - stages/train_graybox.py
      - data/kvlcc2/windows
      - data/kvlcc2/prepared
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
      - params.yaml:
          - seed
          - graybox
          - search.space.graybox
          - common
          - prepare.dt
          - prepare.source
      - vessels/kvlcc2/params.yaml:
          - graybox
          - search.space.graybox
          - prepare.dt
          - prepare.source
    outs:
      - models/kvlcc2/graybox.pt:
          persist: true
      - reports/kvlcc2/train_graybox/coefficients.csv:
          cache: false
          persist: true
      - reports/kvlcc2/train_graybox/candidates.csv:
          cache: false
          persist: true
      - reports/kvlcc2/train_graybox/observers.csv:
          cache: false
          persist: true
      - reports/kvlcc2/train_graybox/details.json:
          cache: false
          persist: true
      - models/kvlcc2/linear.pt:
          persist: true
    metrics:
      - reports/kvlcc2/train_graybox/metrics.json:
          cache: false
          persist: true

  train_hybrid:
    wdir: ../..
    cmd: >-
      python stages/train_hybrid.py data/kvlcc2/windows data/kvlcc2/windows/scaler.json
      reports/kvlcc2/search/best.json models/kvlcc2/graybox.pt models/kvlcc2/hybrid.pt
      reports/kvlcc2/train_hybrid --params vessels/kvlcc2/params.yaml
    deps:
      - stages/train_hybrid.py
      - data/kvlcc2/windows
      - models/kvlcc2/graybox.pt
      - reports/kvlcc2/search/best.json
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
      - params.yaml:
          - seed
          - train
          - hybrid
          - common.ridge_alpha
          - prepare.dt
      - vessels/kvlcc2/params.yaml:
          - train
          - hybrid
          - prepare.dt
    outs:
      - models/kvlcc2/hybrid.pt:
          persist: true
      - reports/kvlcc2/train_hybrid/details.json:
          cache: false
          persist: true
      - reports/kvlcc2/train_hybrid/loss.csv:
          cache: false
          persist: true
    metrics:
      - reports/kvlcc2/train_hybrid/metrics.json:
          cache: false
          persist: true

  evaluate:
    wdir: ../..
    cmd: >-
      python stages/evaluate.py data/kvlcc2/windows data/kvlcc2/prepared
      reports/kvlcc2/evaluate --params vessels/kvlcc2/params.yaml
    deps:
      - stages/evaluate.py
      - data/kvlcc2/windows
      - data/kvlcc2/prepared
      - models/kvlcc2/baseline.pt
      - models/kvlcc2/best.pt
      - models/kvlcc2/hybrid.pt
      - models/kvlcc2/graybox.pt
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
      - params.yaml:
          - common
          - evaluate
          - prepare.dt
          - prepare.source
          - simulate.substeps
      - vessels/kvlcc2/params.yaml:
          - evaluate
          - prepare.dt
          - prepare.source
    outs:
      - reports/kvlcc2/evaluate/details.json:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/series.csv:
          persist: true
      - reports/kvlcc2/evaluate/trajectories.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/multistep.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/position_error_test.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/whole_run.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/whole_run_paths.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/zigzag.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/zigzag_paths.csv:
          persist: true
      - reports/kvlcc2/evaluate/manoeuvres.csv:
          cache: false
          persist: true
      - reports/kvlcc2/evaluate/manoeuvres_paths.csv:
          persist: true
    metrics:
      - reports/kvlcc2/evaluate/metrics.json:
          cache: false
          persist: true

  compare:
    wdir: ../..
    cmd: >-
      python stages/compare.py data/kvlcc2/windows data/kvlcc2/prepared reports/kvlcc2/compare
      --params vessels/kvlcc2/params.yaml
    deps:
      - stages/compare.py
      - data/kvlcc2/windows
      - data/kvlcc2/prepared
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
      - params.yaml:
          - prepare.dt
          - common.horizons
      - vessels/kvlcc2/params.yaml:
          - prepare.dt
    outs:
      - reports/kvlcc2/compare/details.json:
          cache: false
          persist: true
      - reports/kvlcc2/compare/series.csv:
          cache: false
          persist: true
      - reports/kvlcc2/compare/trajectories.csv:
          cache: false
          persist: true
      - reports/kvlcc2/compare/multistep.csv:
          cache: false
          persist: true
      - reports/kvlcc2/compare/position_error_test.csv:
          cache: false
          persist: true
      - reports/kvlcc2/compare/whole_run.csv:
          cache: false
          persist: true
      - reports/kvlcc2/compare/whole_run_paths.csv:
          cache: false
          persist: true
    metrics:
      - reports/kvlcc2/compare/metrics.json:
          cache: false
          persist: true

  monitor:
    wdir: ../..
    cmd: >-
      python stages/monitor.py data/raw data/kvlcc2/windows data/kvlcc2/prepared
      models/kvlcc2/reidentified.pt reports/kvlcc2/monitor --params vessels/kvlcc2/params.yaml
    deps:
      - stages/monitor.py
      - data/external/kvlcc2_hsva
      - data/kvlcc2/windows
      - data/kvlcc2/prepared
      - models/kvlcc2/hybrid.pt
      - models/kvlcc2/best.pt
      - models/kvlcc2/graybox.pt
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
      - params.yaml:
          - seed
          - evaluate.methods
          - prepare
          - monitor
      - vessels/kvlcc2/params.yaml:
          - evaluate.methods
          - prepare
          - monitor
    outs:
      - models/kvlcc2/reidentified.pt:
          persist: true
      - reports/kvlcc2/monitor/checks.csv:
          cache: false
          persist: true
      - reports/kvlcc2/monitor/events.csv:
          cache: false
          persist: true
      - reports/kvlcc2/monitor/details.json:
          cache: false
          persist: true
    metrics:
      - reports/kvlcc2/monitor/metrics.json:
          cache: false
          persist: true

  report:
    wdir: ../..
    cmd: >-
      python stages/report.py reports/kvlcc2 reports/kvlcc2/REPORT.md reports/kvlcc2/figures
      benchmarks/hpo benchmarks/monitor_detection --params vessels/kvlcc2/params.yaml
    deps:
      - stages/report.py
      - benchmarks/hpo/repeats.csv
      - benchmarks/hpo/spread.csv
      - benchmarks/hpo/summary.csv
      - benchmarks/monitor_detection/choice.json
      - benchmarks/monitor_detection/summary.csv
      - reports/kvlcc2/prepare/metrics.json
      - reports/kvlcc2/search/best.json
      - reports/kvlcc2/train_baseline/loss.csv
      - reports/kvlcc2/train_baseline/details.json
      - reports/kvlcc2/search/episodes.csv
      - reports/kvlcc2/search/losses.csv
      - reports/kvlcc2/search/summary.json
      - reports/kvlcc2/train_hybrid/details.json
      - reports/kvlcc2/train_graybox/details.json
      - reports/kvlcc2/train_graybox/coefficients.csv
      - reports/kvlcc2/train_graybox/candidates.csv
      - reports/kvlcc2/evaluate/details.json
      - reports/kvlcc2/evaluate/multistep.csv
      - reports/kvlcc2/evaluate/series.csv
      - reports/kvlcc2/evaluate/trajectories.csv
      - reports/kvlcc2/evaluate/whole_run.csv
      - reports/kvlcc2/evaluate/whole_run_paths.csv
      - reports/kvlcc2/compare/details.json
      - reports/kvlcc2/compare/multistep.csv
      - reports/kvlcc2/compare/series.csv
      - reports/kvlcc2/compare/trajectories.csv
      - reports/kvlcc2/compare/whole_run.csv
      - reports/kvlcc2/compare/whole_run_paths.csv
      - reports/kvlcc2/monitor/checks.csv
      - reports/kvlcc2/monitor/events.csv
      - reports/kvlcc2/monitor/details.json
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
      - params.yaml:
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
      - vessels/kvlcc2/params.yaml:
          - prepare
          - window
          - train
          - train_baseline
          - search
          - hybrid
          - graybox
          - evaluate
          - monitor
    outs:
      - reports/kvlcc2/REPORT.md:
          cache: false
          persist: true
      - reports/kvlcc2/figures:
          cache: false
          persist: true
