# The KVLCC2 tank trials through auvid (README "Your own vessel"): dvc repro vessels/kvlcc2/dvc.yaml
# The roles were fixed before any model was fitted: the two `test` trials are reported, the
# `val` trial chooses every setting, the `ident` trials identify.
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
