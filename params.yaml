# auvid pipeline parameters: `seed` and `common` (what several stages share), then one section
# per stage in pipeline order. A stage reads its own section and those of the stages upstream of it.
# Every value is validated when a stage reads it (src/auvid/params.py); all keys are required.
seed: 2022

common:
  ridge_alpha: 1.0e-6      # ridge penalty (per window) of every linear model: the references of
                           # train_baseline and evaluate, the base of the hybrid
  horizons: [1, 5, 10, 20, 50, 100]  # multi-step rollout lengths (steps of prepare.dt), Eq. 25,
                           # of evaluate and compare

simulate:
  dt: 0.1                  # s, data rate of every log
  substeps: 5              # RK4 steps per sample (h = dt / substeps = 0.02 s)
  ident_samples: 5010      # identification trajectory: 4990 pairs at time step 20 (paper)
  test_samples: 1010       # independent test trajectory (its own excitation seed)
  initial: {z: 50.0, u: 1.5, n: 900.0}   # start depth (m), surge (m/s), propeller (rpm)
  excitation:              # piecewise-constant random commands, each channel its own hold time
    rpm: [600, 1500]
    rudder_deg: [-15, 15]
    stern_deg: [-10, 10]
    hold_s: [2.0, 10.0]
  depth_hold:              # weak loop under the excitation keeps depth and pitch bounded
    z_ref: 50.0            # m
    depth_gain: 0.02       # rad of stern plane per m of depth error
    pitch_gain: 0.3        # rad of stern plane per rad of pitch
  envelope:                # a run that leaves it stops with an error
    max_pitch_deg: 45.0
    min_depth_m: 5.0
  noise:                   # 1-sigma white sensor noise of the recorded logs, SI units
    position: 0.01         # m (x, y, z)
    attitude: 0.0002       # rad (phi, theta, psi)
    linear_velocity: 0.002  # m/s (u, v, w)
    angular_velocity: 0.0002  # rad/s (p, q, r)
  faults:                  # the faulty field-like log data/raw/ident_faulty.csv
    dropout_rate: 0.01     # fraction of rows whose sensor channels are lost (NaN)
    spike_rate: 0.005      # fraction of rows with a spike in one sensor channel
    spike_size: 3.0        # spike height, in standard deviations of that channel's signal
    frozen_runs: 5         # number of times one sensor channel freezes
    frozen_length: 4       # samples a frozen channel repeats its last value
    duplicate_rate: 0.005  # fraction of rows logged twice
    out_of_order_rate: 0.005  # fraction of rows swapped with their successor
    time_jitter_s: 0.0005  # 1-sigma timestamp jitter, s
  change:                  # the changed-vehicle log data/raw/changed_*.csv that `monitor` replays
    samples: 6000          # 600 s: five minutes before the change, five after
    at_s: 300.0            # s from the log's start: the vehicle changes here
    thrust: 0.7            # multipliers (1: unchanged): propeller thrust (a fouled propeller),
    rudder: 1.0            # rudder lift (a damaged fin),
    mass: 1.0              # mass and inertia (a payload; neutral buoyancy kept)

prepare:
  source: simulated        # `simulated`; a field log under data/external/, e.g. data/external/trial.csv;
                           # or `runs`: the logs listed under runs
  runs: []                 # source runs: one log per line, {path: data/external/..., role: ident |
                           # val | test}; each a segment of its split; val runs, if any, are the
                           # validation split (window.n_train is then not read)
  format: csv              # csv | hsva (the HSVA tank's .dat trials: SI, rev/s; the unit keys
                           # below are for CSV logs)
  profile: auv6            # the channels the log records: auv6 (all 12 states and 3 commands) |
                           # surface (x y psi u v r n delta_r: a ship in the horizontal plane) |
                           # a list of them; the others are taken as 0 and never scored
  dt: 0.1                  # s, every log is resampled to this fixed interval
  time_unit: s             # s | ms: unit of a numeric `t` (ISO timestamps are read as such)
  test_source: null        # field logs: a second log for the test split; null: the tail is
                           # the test split, cut off before cleaning
  test_truth: null         # field logs: the test log's true states at its times, in its format
                           # (a simulator's noise-free log, a post-processed navigation), so
                           # that the test scores are also taken against them; null: none
  test_fraction: 0.2       # share of a field log held out as test when test_source is null
  columns: {}              # field-log column -> log-format column, e.g. {roll: phi, rpm: n}
  angle_unit: rad          # rad | deg: unit of phi theta psi p q r delta_r delta_s in the log
  propeller_unit: rpm      # rpm | rps: unit of n in the log
  speed_unit: m/s          # m/s | kn: unit of u v w in the log (or of x_dot y_dot, the
                           # earth-fixed velocities a log may give in their place)
  min_rows: 100            # fewer rows than this is an error
  max_gap_s: 0.5           # gaps up to this are interpolated; longer ones split the log
  spike_threshold: 20.0    # robust z-score (MAD units) of a reading both neighbours miss: spike
  spike_window: 11         # readings over which the spike filter measures its local scale
  spike_floor:             # smallest spike scale per group (SI), so that a smooth (noise-free or
    position: 0.001        # filtered) log is not "repaired" at every kink; these leave the
    attitude: 0.0003       # simulator's truth logs untouched and still find its injected spikes
    linear_velocity: 0.001
    angular_velocity: 0.0004
  frozen_samples: 4        # this many identical readings in a row is a frozen sensor (0: off),
                           # where the channel should have moved: it is noisy, or the velocities
                           # or rates that move it say so (README "Cleaning")

window:
  length: 20               # steps a window holds: the longest time step any model reads (every
                           # search.space.lstm.time_step and configuration must fit)
  history: 40              # rows before those that only the gray-box reads: its actuator lags,
                           # started at the first command, must forget it (5 propeller time
                           # constants; README "Model families"); before a log, its first row
  n_train: paper           # training windows, the first of the identification log (the rest
                           # validate): a count, a share (e.g. 0.8) or `paper`, the paper's
                           # share 4000/4990 (4000 windows on the simulated log)

train:                     # settings shared by every LSTM training
  epochs: 10               # the paper trains 100; 10 keeps `dvc repro` near 15 min
  learning_rate: 0.001     # Adam
  patience: null           # stop after this many epochs without a better val loss; null: fixed
  device: auto             # auto (CUDA when present) | cpu | cuda

train_baseline:            # the "unoptimised" LSTM of Table 5
  config: [50, 50, 8, 10]  # (N_n1, N_n2, N_b, N_ts): the paper's episode 0

search:
  family: lstm             # the family searched: lstm (the paper's, Table 4) | graybox
  objective: mse           # what it minimises: mse, the one-step val MSE (the paper's) | position,
                           # the val open-loop position error after max(common.horizons) steps
  space:                   # a grid per family
    lstm:                  # the paper's grid (Table 2)
      n_n1: [50, 100, 150, 200]
      n_n2: [50, 100, 150, 200]
      batch_size: [8, 16, 32, 64]
      time_step: [5, 10, 15, 20]
    graybox:               # train_graybox fits every candidate, keeps the one whose val rollouts
      propeller_lag_s: [0.6, 0.8, 1.0, 1.2]  # drift least (docs/graybox.md): time constants
      fin_lag_s: [0.05, 0.1, 0.2, 0.4]       # of the actuator lags, and K: fitted on the
      sum_steps: [1, 2, 5, 10, 20]           # change over K steps
  actions: neighbour       # neighbour: one hyperparameter one grid step, or stay | any: jump anywhere
  start: best              # best: every episode after the first starts at the best so far | random
  max_trainings: 30        # budget: distinct configurations trained (the paper: 100 episodes)
  max_episodes: 100        # caps the steps too, should the agent only revisit
  steps_per_episode: 3     # moves per episode (the paper's `any` reading: 1)
  alpha: 0.5               # Q learning rate (Eq. 27)
  gamma: 0.5               # discount (Eq. 27)
  epsilon: {start: 1.0, end: 0.1, decay: 0.7}  # falls linearly over this share of max_trainings
  replay: 0                # stored transitions replayed after each step (they cost no training)

hybrid:                    # the physics-structured family (README "Model families")
  config: search           # search: the configuration the search found | [N_n1, N_n2, N_b, N_ts]
  epochs: 20               # its own (learning rate and device from `train`)
  patience: 3              # stop after this many epochs without a better val loss, keep the best
  rollout_steps: 10        # K of the multi-step training loss (1: the one-step loss); 10 of
                           # {1, 5, 10} on the val split: benchmarks/hybrid_rollout_steps.json
  residual: graybox        # the base the network corrects: graybox (models/graybox.pt) |
                           # ridge (the structured ridge, common.ridge_alpha) | none; graybox
                           # of the two on the val split (10 s position error 0.045 m, ridge
                           # 0.351 m; README "Model families")

graybox:                   # the gray-box family from the equations of motion (docs/graybox.md)
  library: fossen          # its terms: fossen (a 6-DOF underwater vehicle's, docs/graybox.md) |
                           # mmg (a ship's in the horizontal plane: u, v, r; docs/vessels.md)
  terms: [linear, coriolis, quadratic, crossflow, restoring, thrust, fins]  # the library's term
                           # groups (mmg: linear, second, cubic, rudder, asymmetric); its
                           # candidates: search.space.graybox
  integration: trapezoidal  # euler | trapezoidal: the step's terms at its start, or the mean of
                           # those at its start and end (README "Model families")
  instruments: 2           # L > 0: instrumental variables, the terms L windows earlier, so that
                           # the readings' noise does not shrink the coefficients; 0: least squares
                           # (2 of {0, 1, 2, 3} on val: benchmarks/graybox_instruments.csv)
  hull_m: [-1.1, 1.1]      # the hull's extent along the body x axis, aft and fore of the origin
                           # (m): the stations the cross-flow integral runs over (the Sailfish
                           # 210: 2.2 m, the origin at mid-length; docs/vehicle.md)
  refine_dofs: [p]         # the degrees of freedom whose coefficients are then refined on
                           # rollouts (docs/graybox.md); []: the closed-form fit as it is (p of
                           # none, p, all on val: README "Model families")
  refine_steps: 40         # K of those rollouts (40 of 10, 20, 40 on val M^H)
  refine_epochs: 15        # at most; stopped after 3 without a lower val loss
  observer:                # a rollout starts from an observer's estimate over the window's last
    rows: 10               # rows, not from the noisy reading (docs/graybox.md)
    attitude: [0.1, 0.3, 1.0]  # candidate gains, the pair with the lowest val M^H kept: how far
    velocity: [0.1, 0.3, 1.0]  # each step's prediction moves towards the reading of roll and
                           # pitch, and of u..r; 1: the reading itself
  selection: null          # null: the terms fitted at every search.space.graybox candidate, the
                           # one whose val rollouts drift least kept | candidates scored on whole
                           # held-out runs (prepare.source: runs; vessels/kvlcc2/params.yaml)

evaluate:                  # what the evaluate stage scores and the report shows, in this order
  methods:                 # name: its family (null: its checkpoint's), its checkpoint (written by
                           # its train stage; null: fitted by evaluate on the train windows, a
                           # family with a network as its ridge reference: ridge in the network's
                           # place at the longest time step of the networks evaluated), its title
                           # in the tables and its [colour, line] in the figures
    unoptimized: {family: lstm, checkpoint: models/baseline.pt, title: Unoptimized,
                  style: [tab:orange, "--"]}
    optimized: {family: null, checkpoint: models/best.pt, title: Optimized method,
                style: [tab:blue, "-"]}
    hybrid: {family: hybrid, checkpoint: models/hybrid.pt, title: Hybrid (physics-structured),
             style: [tab:red, "-"]}
    graybox: {family: graybox, checkpoint: models/graybox.pt,
              title: Gray-box (equations of motion), style: [tab:cyan, "-"]}
    ridge: {family: lstm, checkpoint: null, title: Ridge, style: [tab:purple, "-."]}
    ridge_structured: {family: hybrid, checkpoint: null, title: "Ridge, physics-structured",
                       style: [tab:brown, "--"]}
  zigzag: false            # true: every test run (prepare.runs) also simulated whole as the
                           # zigzag it was, under the measured rudder and the zigzag rule
  manoeuvres: null         # the standard manoeuvres from every model, from the approach of
                           # the runs (prepare.runs; vessels/kvlcc2/params.yaml)

monitor:                   # online check and re-identification (README "Monitoring")
  source: simulated        # simulated: data/raw/changed_recorded.csv | a log under data/external/
  model: graybox           # graybox | hybrid | optimized: the model it checks and re-identifies
                           # (graybox: the lower error after re-identification on seeds 1-3)
  check_every_s: 5.0       # s of log time between checks (a multiple of prepare.dt)
  window_s: 20.0           # each check scores the last this many seconds
  drift_s: 5.0             # length of the open-loop rollouts of the drift score
  test: threshold          # threshold | cusum: the alarm rule; both levels below are set for at
                           # most 0.05 false alarms per hour on 10 h of unchanged validation
                           # missions, the rule on validation delays (benchmarks/monitor_detection)
  sigma: 3.27              # threshold: alarm above this multiple of the model's validation error
  cusum_reference: 3.0     # cusum: a score above this multiple adds evidence, one below removes it
  cusum_threshold: 0.18    # cusum: alarm above this much evidence (a sum of log scores)
  change_start: change_point  # where a change's data begins: window (the start of the window
                           # that alarmed) | change_point (the row in it after which the one-step
                           # error rose, monitor.scoring): seeds 1-3, benchmarks/monitor_start.csv
  min_data_s: 40.0         # a re-identification trains on at least this many seconds
  holdout_s: 10.0          # the newest seconds, held back: the new model is kept if better there
  follow_s: 320.0          # after a swap, re-identify on all the data since the change each time
                           # it has doubled, until it spans this many seconds (0: only when alarmed)
  max_data_s: 320.0        # a re-identification trains on at most the newest this many seconds;
                           # it and follow_s: seeds 1-3 (benchmarks/monitor_follow_choice.csv)
  ridge_alpha: 0.001       # penalty of the closed-form refit (the gray-box's factors, the hybrid's
                           # linear part; null: none): seeds 1-3 (monitor_graybox_choice.csv)
  epochs: 0                # then this many epochs of the network, from its current weights
                           # (the hybrid; epochs: seeds 1-3 too, monitor_tuning.json)
  learning_rate: 0.001
  original_share: 1.0      # original training windows mixed in, per new window

report:
  stretch_s: [0.0, 60.0]   # part of the test trajectory drawn in Figures 10-13, s from its start

table:                     # the exhaustive table of the grid: dvc repro benchmarks/hpo/dvc.yaml
  seeds: [2022, 1, 2]      # every configuration of search.space.lstm is trained once per seed
  workers: 0               # local Ray workers (one CPU and one torch thread each); 0: one per core
  address: null            # an existing Ray cluster, e.g. 10.0.0.1:6379 (RAY_ADDRESS overrides)
