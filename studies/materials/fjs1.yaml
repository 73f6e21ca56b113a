# FJS-1, a Japanese lunar regolith simulant, as a DEM soil for LIGGGHTS at the
# `standard` preset (10 mm grains, E = 1e7 Pa). Written by
#   gslrun calibrate --material studies/materials/fjs1-search-epsd2.yaml \
#       --fidelity standard --search --budget 9 --jobs 2 --out runs/calibration/fjs1-epsd2-search
# on 2026-12-15 (the chosen point confirmed on 2 packings); `provenance` at the
# end is that search's record. The targets are NOT all met: spheres with epsd2
# rolling resistance reach the friction angle and come within 6 % of the loose
# density, but not the 2.4 kPa cohesion (0.55 kPa): cohesion that high loosens
# the pour to ~1290 kg/m3 and lowers phi (docs/calibration.md, "The standard
# search"). Every value carries its source, or "assumed" with the reason.
# Young's modulus and grain size belong to the fidelity preset.
name: FJS-1
grain_density:
  value: 2890.0
  unit: kg/m3
  source: measured FJS-1 particle density, Omura & Ishigami (paper in shared/paper,
    Sec. 3.2)
poisson_ratio:
  value: 0.3
  source: 'assumed: usual DEM value for silicate grains'
soil_soil:
  restitution:
    value: 0.3
    source: 'assumed: typical for angular basaltic sand'
  sliding_friction:
    value: 0.4
    source: tuned by `gslrun calibrate --search` (see provenance)
  rolling_friction:
    value: 0.45
    source: tuned by `gslrun calibrate --search` (see provenance)
soil_wall:
  restitution:
    value: 0.3
    source: 'assumed: as soil-soil'
  sliding_friction:
    value: 0.5
    source: 'assumed: grain on aluminium wheel'
  rolling_friction:
    value: 0.1
    source: assumed
rolling_model:
  value: epsd2
  source: elastic-plastic spring rolling resistance (the paper's linear-spring rolling
    limit, Eq. A.5-A.6); not whitelisted in LIGGGHTS 3.8
cohesion:
  energy_density:
    value: 62500.0
    unit: J/m3
    source: tuned by `gslrun calibrate --search` (see provenance)
  wall_energy_density:
    value: 0.0
    unit: J/m3
    source: 'assumed: no adhesion of the soil to the wheel or the walls'
  scales_with_gravity: true
  reference_gravity:
    value: 9.81
    unit: m/s2
    source: the gravity at which energy_density holds (calibration at Earth g)
targets:
  min_bulk_density:
    value: 1623.0
    unit: kg/m3
    state: loosest state of dry FJS-1 (the low end of its bulk density range 1623-2100
      kg/m3)
    source: 'secondary (third-hand): Hurrell, Takehana, Uno & Yoshida 2025 (Space
      Sci. Rev. 221, art. 37), Table 2, as relayed by GitHub Autonomous-Mission-Systems-Lab/roverdevkit
      data/soil_simulants.csv row Hurrell2025_FJS1 (''loose (~25% rel. density, bulk
      1623-2100)''); read as rho_min-rho_max, which fits the quoted relative density
      (Dr of their 1740 kg/m3 bed: 30 %)'
  cohesion:
    value: 2400.0
    unit: Pa
    state: not given; direct shear per Omura & Ishigami Sec. 3.2
    source: 'secondary (third-hand): Ozaki et al. 2023 (the paper''s own source),
      as quoted in Hurrell et al. 2025 Table 2 and relayed by roverdevkit data/soil_simulants.csv
      (''cohesion 2.4 kPa via Ozaki et al. 2023''). Not used: c = 8.13 kPa of the
      Lunar-Regolith-Database (leoniegasteiner, Dataset_Simulants.csv) and lrs-dashboard,
      which credit a paper on magnetism and give no test or state'
  friction_angle:
    value: 39.4
    unit: deg
    state: not given (test type and density unknown)
    source: 'secondary: GitHub leoniegasteiner/Lunar-Regolith-Database Dataset_Simulants.csv
      row FJS-1 (phi 39.4, c 8.13, test NA, bulk density NA), crediting Maki Syou
      & Jing Han 2014; repeated by roperete/lrs-dashboard public/data/simulant.json
      (S019). The only published FJS-1 angle found'
search_bounds:
  sliding_friction:
  - 0.2
  - 1.0
  rolling_friction:
  - 0.0
  - 0.6
  cohesion_energy_density:
  - 0.0
  - 1000000.0
provenance:
  tuned_by: gslrun calibrate --search
  rolling_model: epsd2
  command: gslrun calibrate --material studies/materials/fjs1-search-epsd2.yaml --fidelity
    standard --search --budget 9 --jobs 2 --out runs/calibration/fjs1-epsd2-search
  date: '2026-12-15T03:33:02Z'
  from_material_file: studies/materials/fjs1-search-epsd2.yaml
  fidelity: standard
  grain_radius_m: 0.005
  youngs_modulus_pa: 10000000.0
  normal_stresses_pa:
  - 2000.0
  - 5000.0
  - 10000.0
  method: 'sequential linear response surfaces: 2^(3-1) fractional factorial + centre
    (5 evaluations, parallel), then refits of weighted first-order models and bounded
    least-squares proposals; k_c in sqrt coordinates'
  budget: 9
  evaluations_spent: 9
  stopped_because: budget spent
  best_index: 2
  best_measured:
    min_bulk_density: 1521.5430494179936
    cohesion: 549.4151740077278
    friction_angle: 37.00821744001672
  packings: 1
  best_measured_packings:
  - min_bulk_density: 1513.7973161498717
    cohesion: 406.7108345219128
    friction_angle: 38.374495167522504
  - min_bulk_density: 1529.2887826861158
    cohesion: 692.119513493543
    friction_angle: 35.64193971251095
  best_spread:
    min_bulk_density: 15.491466536244161
    cohesion: 285.4086789716302
    friction_angle: 2.732555455011557
  best_within_tolerance: false
  tolerances:
    min_bulk_density: 48.69
    cohesion: 500.0
    friction_angle: 1.5
  kc_transform: sqrt
  evaluations:
  - index: 0
    parameters:
      sliding_friction: 0.4
      rolling_friction: 0.15
      cohesion_energy_density: 562500.0
    measured:
      min_bulk_density: 1326.0089724001705
      cohesion: 1930.3373606269404
      friction_angle: 31.155344169018633
    misfit: 68.2986509853207
    wall_time_s: 0.2018951530008053
    reused: true
    packings: 1
    settled: false
    measured_packings:
    - min_bulk_density: 1326.0089724001705
      cohesion: 1930.3373606269404
      friction_angle: 31.155344169018633
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -6.099630881080911
      cohesion: -0.9393252787461193
      friction_angle: -5.496437220654244
    within_tolerance: false
    stage: initial
    unit:
    - 0.25
    - 0.25
    - 0.75
    failed: ''
  - index: 1
    parameters:
      sliding_friction: 0.8
      rolling_friction: 0.15
      cohesion_energy_density: 62500.0
    measured:
      min_bulk_density: 1560.467617325515
      cohesion: 467.64086353646917
      friction_angle: 31.37992910920101
    misfit: 45.17281391448037
    wall_time_s: 0.1977559939987259
    reused: true
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1560.467617325515
      cohesion: 467.64086353646917
      friction_angle: 31.37992910920101
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -1.2842962143044776
      cohesion: -3.8647182729270617
      friction_angle: -5.346713927199325
    within_tolerance: false
    stage: initial
    unit:
    - 0.7500000000000001
    - 0.25
    - 0.25
    failed: ''
  - index: 2
    parameters:
      sliding_friction: 0.4
      rolling_friction: 0.45
      cohesion_energy_density: 62500.0
    measured:
      min_bulk_density: 1521.5430494179936
      cohesion: 549.4151740077278
      friction_angle: 37.00821744001672
    misfit: 20.583098694638906
    wall_time_s: 0.20586939100030577
    reused: true
    packings: 2
    settled: true
    measured_packings:
    - min_bulk_density: 1513.7973161498717
      cohesion: 406.7108345219128
      friction_angle: 38.374495167522504
    - min_bulk_density: 1529.2887826861158
      cohesion: 692.119513493543
      friction_angle: 35.64193971251095
    spread:
      min_bulk_density: 15.491466536244161
      cohesion: 285.4086789716302
      friction_angle: 2.732555455011557
    std:
      min_bulk_density: 10.954121038302723
      cohesion: 201.8144123103341
      friction_angle: 1.9322084922069638
    errors_in_tolerances:
      min_bulk_density: -2.0837328112960845
      cohesion: -3.7011696519845447
      friction_angle: -1.5945217066555177
    within_tolerance: false
    stage: initial
    unit:
    - 0.25
    - 0.75
    - 0.25
    failed: ''
    confirmed_on_packings: 2
  - index: 3
    parameters:
      sliding_friction: 0.8
      rolling_friction: 0.45
      cohesion_energy_density: 562500.0
    measured:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    misfit: .inf
    wall_time_s: 0.0
    reused: false
    packings: 0
    settled: false
    measured_packings: []
    spread:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    std:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    errors_in_tolerances:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    within_tolerance: false
    stage: initial
    unit:
    - 0.7500000000000001
    - 0.75
    - 0.75
    failed: 'fill-9af92afa6624493d: the shear specimen stalled at 1166 times the settling
      threshold instead of coming to rest; no test of this point is run'
  - index: 4
    parameters:
      sliding_friction: 0.6
      rolling_friction: 0.3
      cohesion_energy_density: 250000.0
    measured:
      min_bulk_density: 1290.6492226217642
      cohesion: 1267.1536683657412
      friction_angle: 32.5670603232399
    misfit: 72.47632635577162
    wall_time_s: 0.17918655999892508
    reused: true
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1290.6492226217642
      cohesion: 1267.1536683657412
      friction_angle: 32.5670603232399
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -6.825852893371037
      cohesion: -2.2656926632685175
      friction_angle: -4.5552931178400655
    within_tolerance: false
    stage: initial
    unit:
    - 0.49999999999999994
    - 0.5
    - 0.5
    failed: ''
  - index: 5
    parameters:
      sliding_friction: 1.0
      rolling_friction: 0.503585
      cohesion_energy_density: 491238.0
    measured:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    misfit: .inf
    wall_time_s: 0.0
    reused: false
    packings: 0
    settled: false
    measured_packings: []
    spread:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    std:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    errors_in_tolerances:
      min_bulk_density: .nan
      cohesion: .nan
      friction_angle: .nan
    within_tolerance: false
    stage: sequential
    unit:
    - 1.0
    - 0.8393083333333333
    - 0.7008837278750306
    failed: 'fill-cc7430021867b6b5: the shear specimen stalled at 928 times the settling
      threshold instead of coming to rest; no test of this point is run'
  - index: 6
    parameters:
      sliding_friction: 0.7
      rolling_friction: 0.476792
      cohesion_energy_density: 226045.0
    measured:
      min_bulk_density: 1289.3338375255098
      cohesion: 1378.9007323954218
      friction_angle: 33.46603260234816
    misfit: 66.78214422097649
    wall_time_s: 0.04381688600187772
    reused: true
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1289.3338375255098
      cohesion: 1378.9007323954218
      friction_angle: 33.46603260234816
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -6.85286840161204
      cohesion: -2.0421985352091565
      friction_angle: -3.9559782651012276
    within_tolerance: false
    stage: sequential
    unit:
    - 0.6249999999999999
    - 0.7946533333333333
    - 0.4754418997101539
    failed: ''
  - index: 7
    parameters:
      sliding_friction: 0.630761
      rolling_friction: 0.6
      cohesion_energy_density: 29066.9
    measured:
      min_bulk_density: 1518.3745428423063
      cohesion: 352.85532757526755
      friction_angle: 40.621862788152015
    misfit: 22.044113418760467
    wall_time_s: 0.04769543799920939
    reused: true
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1518.3745428423063
      cohesion: 352.85532757526755
      friction_angle: 40.621862788152015
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -2.148807910406526
      cohesion: -4.094289344849465
      friction_angle: 0.8145751921013442
    within_tolerance: false
    stage: sequential
    unit:
    - 0.5384512499999999
    - 1.0
    - 0.1704901756700368
    failed: ''
  - index: 8
    parameters:
      sliding_friction: 1.0
      rolling_friction: 0.6
      cohesion_energy_density: 10464.3
    measured:
      min_bulk_density: 1509.6502141579947
      cohesion: 573.999558107835
      friction_angle: 42.540665509335454
    misfit: 23.140545528008758
    wall_time_s: 0.060010192999470746
    reused: true
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1509.6502141579947
      cohesion: 573.999558107835
      friction_angle: 42.540665509335454
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -2.3279890294106655
      cohesion: -3.65200088378433
      friction_angle: 2.0937770062236374
    within_tolerance: false
    stage: sequential
    unit:
    - 1.0
    - 1.0
    - 0.10229516117588358
    failed: ''
