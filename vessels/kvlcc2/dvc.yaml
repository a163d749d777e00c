# The KVLCC2 tank trials (data/external/kvlcc2_hsva) through auvid, outside the default pipeline:
#   dvc repro vessels/kvlcc2/dvc.yaml
# About 20 minutes on 2 cores (up to 40 on a slower machine). Another vessel: copy this folder,
# list its trials in its params.yaml.
stages:
  identify:
    wdir: ../..
    cmd: python vessels/identify.py vessels/kvlcc2/params.yaml reports/kvlcc2/identify
    deps:
      - vessels/identify.py
      - src/auvid/data/consistency.py
      - src/auvid/data/hsva.py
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
      - src/auvid/hpo/qlearning.py
      - src/auvid/hpo/search.py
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
      - src/auvid/schema.py
      - src/auvid/sources.py
      - src/auvid/tracking.py
      - src/auvid/vesselparams.py
      - data/external/kvlcc2_hsva
    params:
      - vessels/kvlcc2/params.yaml:
          - seed
          - runs
          - read
          - graybox
          - lstm
          - train
      - params.yaml:       # the project's: the search agent's settings (its budget is lstm's)
          - search.actions
          - search.start
          - search.alpha
          - search.gamma
          - search.epsilon
          - search.steps_per_episode
          - search.max_episodes
          - search.replay
    outs:
      - reports/kvlcc2/identify:
          cache: false
          persist: true

  evaluate:
    wdir: ../..
    cmd: >-
      python vessels/evaluate.py vessels/kvlcc2/params.yaml reports/kvlcc2/identify
      reports/kvlcc2/evaluate
    deps:
      - vessels/evaluate.py
      - src/auvid/data/consistency.py
      - src/auvid/data/hsva.py
      - src/auvid/data/profiles.py
      - src/auvid/data/runs.py
      - src/auvid/data/scaling.py
      - src/auvid/data/windowing.py
      - src/auvid/errors.py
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
      - src/auvid/physics/kinematics.py
      - src/auvid/physics/planar.py
      - src/auvid/physics/vehicle.py
      - src/auvid/report/figures.py
      - src/auvid/report/operating.py
      - src/auvid/report/tables.py
      - src/auvid/report/vessel.py
      - src/auvid/schema.py
      - src/auvid/vesselparams.py
      - reports/kvlcc2/identify
      - data/external/kvlcc2_hsva
    params:
      - vessels/kvlcc2/params.yaml:
          - runs
          - read
          - graybox.selection
          - graybox.balance
          - evaluate
    outs:
      - reports/kvlcc2/evaluate:
          cache: false
          persist: true
