# The KVLCC2 tank trials through the pipeline's stages: dvc repro vessels/kvlcc2/dvc.yaml
# What differs from the project's params.yaml; every other key is its (`extends`: a key of a
# section given here replaces the project's value whole).
# The roles were fixed before any model was fitted: the two `test` runs are reported; the `ident`
# runs identify, the `val` run stops the networks, and the gray-box's settings are chosen on the
# ident and val runs (graybox.selection).
extends: ../../params.yaml

prepare:
  source: runs
  runs:                    # a trial per line: path (under data/external/), role (ident | val | test)
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_10_01.dat, role: ident}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_10_10_P.dat, role: ident}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_15_01.dat, role: ident}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_05.dat, role: ident}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_25_05.dat, role: ident}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_30_05.dat, role: ident}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_10_05.dat, role: val}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_15_05.dat, role: test}
    - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_10_S.dat, role: test}
  format: hsva             # the HSVA .dat format: SI units, rev/s
  profile: surface         # x y psi u v r n delta_r: the horizontal plane
  dt: 0.05                 # s: the tank's 20 Hz
  frozen_samples: 0        # off: the tank's logger repeats readings (the carriage's rudder and
                           # position channels step) where nothing froze

window:
  history: 0               # no actuator lag to forget: the ship's terms read the rudder as it is

train:                     # every network's training (the baseline's, the search's)
  epochs: 10
  learning_rate: 0.001     # Adam
  patience: 10             # the epoch with the lowest val loss is kept
  device: cpu

train_baseline:
  config: [50, 50, 32, 10] # the corner of the ship's grid (search.space.lstm)

search:
  space:
    lstm:                  # the grid the search moves through (N_n1, N_n2, N_b, N_ts)
      n_n1: [50, 100]
      n_n2: [50, 100]
      batch_size: [32, 64]
      time_step: [5, 10, 20]
    graybox: {propeller_lag_s: [0.0], fin_lag_s: [0.0], sum_steps: [1]}  # unread: selection
  max_trainings: 6         # configurations trained on the ident runs, each scored by its
                           # one-step MSE on the val run

hybrid:                    # the search's configuration on the gray-box, trained from `seed`
  epochs: 10
  patience: 10
  rollout_steps: 1         # the one-step loss

graybox:                   # the manoeuvring model from the equations of motion (docs/vessels.md)
  library: mmg             # the ship's MMG/Abkowitz-type terms (models/mmg.py)
  terms: [linear, second, cubic, rudder, asymmetric]  # unread: selection.terms are the candidates
  refine_dofs: []
  observer: {rows: 10, attitude: [1.0], velocity: [1.0]}  # none: rollouts start from the record
  selection:               # candidates scored on whole runs they were not fitted on
    terms:                 # candidate term libraries (the linear terms alone among them)
      - [linear]
      - [linear, second]
      - [linear, second, cubic]
      - [linear, second, cubic, rudder]
      - [linear, second, asymmetric]
    ridge_alpha: [1.0e-6, 1.0e-4]  # ridge penalty per sample, on standardised terms
    run_offsets: [false, true]  # true: every fitted run its own intercept (its own asymmetry:
                           # the neutral rudder angle differs from run to run); a held-out run
                           # gets their mean
    sum_steps: [1, 5, 20, 40, 80]  # K: each rate fitted as its mean over K rows (20 Hz) on the
                           # mean terms over them; 1 is the one-step change
    folds: leave_one_out   # val (fitted on the ident runs, simulated over the val runs) |
                           # leave_one_out (each ident and val run simulated by the candidate
                           # fitted on the others; the chosen one then fitted on them all)
    balance: fitted        # the yaw balance every prediction is made with: fitted (the
                           # fitted runs' mean) | approach (fitted on the run's approach, up
                           # to its first execute); docs/vessels.md "Predictions"

evaluate:
  methods:                 # name: family, checkpoint, title, [colour, line]
    unoptimized: {family: lstm, checkpoint: models/kvlcc2/baseline.pt, title: Unoptimized,
                  style: [tab:olive, "--"]}
    optimized: {family: null, checkpoint: models/kvlcc2/best.pt, title: "LSTM (the paper's)",
                style: [tab:blue, "--"]}
    hybrid: {family: hybrid, checkpoint: models/kvlcc2/hybrid.pt,
             title: hybrid (LSTM on the gray-box), style: [tab:orange, "-"]}
    graybox: {family: graybox, checkpoint: models/kvlcc2/graybox.pt,
              title: gray-box (MMG-type terms), style: [tab:cyan, "-"]}
    linear: {family: graybox, checkpoint: models/kvlcc2/linear.pt, title: linear,
             style: [tab:purple, "-."]}
    ridge: {family: lstm, checkpoint: null, title: Ridge, style: [tab:gray, "-."]}
    ridge_structured: {family: hybrid, checkpoint: null, title: "Ridge, physics-structured",
                       style: [tab:brown, "--"]}
  zigzag: true             # every test run also simulated whole as the zigzag it was
  manoeuvres:              # the standard manoeuvres from every model, from the runs' approach
    length_m: 7.0          # the model's Lpp (data/external/kvlcc2_hsva/ship_data.yml)
    scale: 45.714          # lambda: the 320 m ship (HSVA's test report)
    turns_deg: [35, -35]   # turning circles
    zigzags_deg: [[10, 10], [20, 20]]
    seconds: 180           # each, at the model's scale (20 min at the ship's)

monitor:
  source: simulated        # nothing to check: the trials record no change (README "Monitoring")
