# The KVLCC2 tank trials through auvid (README "Your own vessel"): dvc repro vessels/kvlcc2/dvc.yaml
# The roles were fixed before any model was fitted: the two `test` trials are reported; the
# `ident` trials identify, the `val` trial stops the LSTM, and the gray-box's settings are chosen
# on the ident and val trials (graybox.selection).
seed: 2022
runs:                      # a trial per line: path (under data/external/), role (ident | val | test)
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_10_01.dat, role: ident}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_10_10_P.dat, role: ident}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_15_01.dat, role: ident}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_05.dat, role: ident}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_25_05.dat, role: ident}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_30_05.dat, role: ident}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_10_05.dat, role: val}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_15_05.dat, role: test}
  - {path: data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_10_S.dat, role: test}
read:                      # how every run is read
  format: hsva             # hsva (the HSVA .dat format) | csv (any logger: the two keys below)
  columns: {}              # csv: the log's column -> channel: t x y psi u v (or x_dot y_dot,
                           # earth-fixed) r phi delta_r n
  units: {}                # csv: a channel's unit where it is not SI, e.g. {psi: deg, u: kn,
                           # n: rpm}; angles are rad and the propeller rev/s otherwise
graybox:                   # the manoeuvring model from the equations of motion (docs/vessels.md)
  terms:                   # candidate term libraries; the val trial picks one with its penalty
    - [linear]
    - [linear, second]
    - [linear, second, cubic]
    - [linear, second, cubic, rudder]
    - [linear, second, asymmetric]
  ridge_alpha: [1.0e-6, 1.0e-4]  # ridge penalty per sample, on standardised terms
  trial_offsets: [false, true]  # true: every ident trial its own intercept (its own asymmetry:
                           # the neutral rudder angle differs from trial to trial); a held-out
                           # trial gets their mean
  sum_steps: [1, 5, 20, 40, 80]  # K: each rate fitted as its mean over K rows (20 Hz) on the
                           # mean terms over them; 1 is the one-step change
  selection: leave_one_out # how a candidate is scored: val (fitted on the ident trials, simulated
                           # over the val trials) | leave_one_out (each ident and val trial
                           # simulated by the candidate fitted on the others; the chosen one is
                           # then fitted on them all): 7 trials' yaw balances judge the
                           # intercepts, not one
  balance: reversals       # the yaw balance a replay of the measured rudder is scored with:
                           # reversals (the scored trial's, from its rudder log: the shift that
                           # puts the replay's heading at the switching angle at each reversal)
                           # | own (the scored trial's, fitted on its heading: a diagnostic) |
                           # fitted (the mean of the fitted trials'); docs/vessels.md
lstm:                      # the paper's network on the ship's channels, its configuration found
                           # by the paper's Q-learning search (params.yaml `search` settings)
  space:                   # the grid it moves through (N_n1, N_n2, N_b, N_ts)
    n_n1: [50, 100]
    n_n2: [50, 100]
    batch_size: [32, 64]
    time_step: [5, 10, 20]
  max_trainings: 6         # configurations trained on the ident trials, each scored by its
                           # one-step MSE on the val trial
train:                     # every network's training (the search's, the hybrid's), as
                           # params.yaml's; the hybrid is the search's configuration on the
                           # gray-box, trained from `seed`
  epochs: 10
  learning_rate: 0.001     # Adam
  patience: 10             # the epoch with the lowest val loss is kept
  device: cpu              # auto (CUDA when present) | cpu | cuda
evaluate:
  methods:                 # the families simulated, in the report's order: name -> its title
                           # and its style in the figures (matplotlib colour, line)
    graybox: {title: gray-box (MMG-type terms), style: [tab:cyan, "-"]}
    linear: {title: linear, style: [tab:purple, "-."]}
    hybrid: {title: hybrid (LSTM on the gray-box), style: [tab:orange, "-"]}
    lstm: {title: LSTM (the paper's), style: [tab:blue, "--"]}
    dead_reckoning: {title: dead reckoning, style: [tab:green, ":"]}
