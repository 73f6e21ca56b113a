# The search input of FJS-1 at the shipped study's E (2.4e8 Pa, studies/omura2025.yaml):
# studies/materials/fjs1.yaml with narrower search bounds around where that E needs the soil.
# Why: at 2.4e8 Pa the shipped contact values (tuned at 1e7 Pa) give phi 43.4 deg and
# c 1.56 kPa against the targets 39.4 and 2.4 (bulk density 1609 against 1623; 2 packings:
# gslrun calibrate --fidelity standard --set youngs_modulus=2.4e8 --packings 2 --jobs 2
# --out runs/calibration/fjs1-standard-e2.4e8; docs/results/soil-calibration.md).
# Bounds (assumed, DEM parameters of 10 mm parcels, not grain properties): phi must fall by
# about 4 deg with mu already at 0.3, so mu and mu_r reach below the 1e7 search's bounds;
# k_c (in the file's frame, at E = 1e7 Pa, carried by (E / 1e7)^(2/3)) spans 0.5x-2.6x the
# shipped value, where c of 1.5-2.5 kPa lies.
# Searched by:
#   gslrun calibrate --material studies/materials/fjs1-search-e2.4e8.yaml --fidelity standard \
#       --set youngs_modulus=2.4e8 --search --budget 9 --jobs 2 --out runs/calibration/fjs1-search-e2.4e8
# Its contact values, targets and sources are the shipped file's (studies/materials/fjs1.yaml).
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
    value: 0.3
    source: tuned by `gslrun calibrate --search` (see provenance)
  rolling_friction:
    value: 0.462621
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
    value: 194426.0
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
  reference_youngs_modulus:
    value: 1.0e+7
    unit: Pa
    source: 'the Young''s modulus at which energy_density was tuned (the standard preset,
      provenance.youngs_modulus_pa); a preset of another E gets k_c x (E / 1e7 Pa)^(2/3),
      which keeps c by the contact-area law (docs/results/soil-calibration.md, "At another stiffness")'
  measured_at:
    # A physical cohesion (a study's cohesion.scales_with_gravity: false) on the Moon:
    # the contact-area law's k_c (6.42e5 J/m3) made c = 10.97 kPa there, five times
    # the Earth soil's 2.2 kPa (docs/results/physical-cohesion.md, "Why the measured lunar k_c")
    - gravity:
        value: 1.635
        unit: m/s2
        source: the Moon, the studies' target (9.81 / 6, as in Omura & Ishigami)
      particle_radius:
        value: 0.005
        unit: m
        source: the standard preset's grain (10 mm diameter), where the top-level values hold
      youngs_modulus:
        value: 1.0e+7
        unit: Pa
        source: the standard preset's E, the same on the Moon (fixed E)
      scales_with_gravity: false
      energy_density:
        value: 3.0e+5
        unit: J/m3
        source: 'measured 2026-12-23: a lunar direct shear (scripts/lunar_shear_probe.py, one packing,
          stresses / 6, clock x sqrt(6)) gave peaks within +1, +10 and +17 % of the Earth soil''s
          envelope (c 2.2 kPa, phi 38.3 deg) at the same plane stresses; its own fit over them:
          c 1.25 kPa, phi 51.1 deg (docs/results/physical-cohesion.md, "Why the measured lunar k_c")'
  after_pour:
    value: true
    source: 'modelling choice (docs/explanation/cohesion-under-gravity.md, ''Cohesion after the pour''):
      dry FJS-1 pours at a solid fraction of 0.56, which a 10 mm parcel with the adhesion
      of c = 2.4 kPa does not; its cohesion is switched on once the soil lies, as
      bonds are installed after packing in bonded-grain DEM'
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
grains:
- particle_radius:
    value: 0.0035
    unit: m
    source: the standard preset's grain at --grain-diameter 0.007 (7 mm grains, the
      grain-size convergence study; gslrun/fidelity.py)
  youngs_modulus:
    value: 1.0e+7
    unit: Pa
    source: the standard preset's Young's modulus
  sliding_friction:
    value: 0.3
    source: 'the standard''s tuned value, kept: the loose density (which it sets) is
      already met at this grain'
  rolling_friction:
    value: 0.462621
    source: 'the standard''s tuned value, kept: a step to 0.37 did not lower phi at
      this grain (docs/results/soil-calibration.md, "Contact values per grain")'
  cohesion_energy_density:
    value: 220000.0
    unit: J/m3
    source: 'raised from the standard''s 1.94e5 so that c at this grain meets its
      target (1.83 kPa with the standard''s value); see provenance'
  provenance:
    tuned_by: one linear step in k_c from the standard's values measured at this grain
    command: gslrun calibrate --material docs/calibration/standard-d7mm-kc/material.yaml --fidelity standard --grain-diameter 0.007 --packings 4 --jobs 2 --timeout 7200 --out runs/calibration/fjs1-d7mm-kc
    date: '2026-12-22T08:26:00Z'
    packings: 4
    measured:
      min_bulk_density: 1640 (packings 1640, 1640, 1634, 1647)
      cohesion_kpa: 2.212 (packings 1.83, 2.316, 2.498, 2.203)
      friction_angle_deg: 40.3 (packings 42.26, 39.69, 39.93, 39.31)
    report: docs/calibration/standard-d7mm-kc/report.md
- particle_radius:
    value: 0.0035
    unit: m
    source: the mean grain radius of the reference preset until 2026-12-23 (7 mm grains;
      the `reference-7mm` scene of studies/benchmarks/plans/full.yaml)
  youngs_modulus:
    value: 2.0e+7
    unit: Pa
    source: that scene's Young's modulus at the reference gravity
  sliding_friction:
    value: 0.3
    source: 'the standard''s tuned value, kept: at its lower search bound, and the loose
      density (which it sets) already met at this grain'
  rolling_friction:
    value: 0.22
    source: 'tuned at that scene by two linear steps from the standard''s
      point (docs/results/soil-calibration.md, "At another stiffness"); see provenance'
  cohesion_energy_density:
    value: 263000.0
    unit: J/m3
    source: 'tuned with rolling_friction (see provenance); told at cohesion.reference_youngs_modulus
      (1e7 Pa) as the top-level value: 4.175e+05 J/m3 acts at E = 2e7 Pa'
  provenance:
    tuned_by: linear steps from 3 one-packing probes, evaluated by gslrun calibrate
    command: gslrun calibrate --material docs/calibration/reference-tuned/material.yaml --fidelity reference --packings 2 --jobs 2 --timeout 7200 --out runs/calibration/fjs1-reference-step2
    date: '2026-12-22T03:23:03Z'
    packings: 2
    measured:
      min_bulk_density: 1642.0 (packings 1640.8, 1643.2)
      cohesion_kpa: 2.123 (packings 2.031, 2.214)
      friction_angle_deg: 40.12 (packings 39.99, 40.25)
    report: docs/calibration/reference-tuned/report.md
- particle_radius:
    value: 0.00175
    unit: m
    source: the standard preset's grain at --grain-diameter 0.0035 (3.5 mm grains, the
      paper's parcel; the grain-size convergence study; gslrun/fidelity.py)
  youngs_modulus:
    value: 1.0e+7
    unit: Pa
    source: the standard preset's Young's modulus
  sliding_friction:
    value: 0.3
    source: 'the standard''s tuned value, kept: the loose density (which it sets) is
      already met at this grain (1622 kg/m3)'
  rolling_friction:
    value: 0.462621
    source: 'the standard''s tuned value, kept: phi already met at this grain (40.3 deg)'
  cohesion_energy_density:
    value: 225000.0
    unit: J/m3
    source: 'raised from the standard''s 1.94e5 so that c at this grain meets its
      target (1.77 kPa with the standard''s value); see provenance'
  provenance:
    tuned_by: one linear step in k_c from the standard's values measured at this grain, by the 7 mm grain's slope
    command: gslrun calibrate --material docs/calibration/standard-d3.5mm-kc/material.yaml --fidelity standard --grain-diameter 0.0035 --packings 4 --jobs 2 --timeout 7200 --out runs/calibration/fjs1-d3.5mm-kc
    date: '2026-12-22T14:13:00Z'
    packings: 4
    measured:
      min_bulk_density: 1625 (packings 1617, 1628, 1629, 1626)
      cohesion_kpa: 2.201 (packings 2.398, 1.947, 2.192, 2.268)
      friction_angle_deg: 40.73 (packings 40.41, 42.03, 40.43, 40.06)
    report: docs/calibration/standard-d3.5mm-kc/report.md
search_bounds:
  sliding_friction:
  - 0.15
  - 0.4
  rolling_friction:
  - 0.1
  - 0.5
  cohesion_energy_density:
  - 100000.0
  - 500000.0
provenance:
  tuned_by: gslrun calibrate --search
  rolling_model: epsd2
  command: gslrun calibrate --material studies/materials/fjs1-search-after-pour.yaml
    --fidelity standard --search --budget 9 --jobs 2 --out runs/calibration/fjs1-after-pour-search
  date: '2026-12-15T08:11:37Z'
  from_material_file: studies/materials/fjs1-search-after-pour.yaml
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
  stopped_because: 'evaluation #8 is within tolerance on all three'
  best_index: 8
  best_measured:
    min_bulk_density: 1645.1509268985462
    cohesion: 2204.5313403342607
    friction_angle: 38.33567156967693
  packings: 1
  best_measured_packings:
  - min_bulk_density: 1643.739952571989
    cohesion: 2055.854603960155
    friction_angle: 39.44689973758125
  - min_bulk_density: 1646.5619012251034
    cohesion: 2353.208076708366
    friction_angle: 37.22444340177261
  best_spread:
    min_bulk_density: 2.8219486531143048
    cohesion: 297.35347274821106
    friction_angle: 2.222456335808637
  best_within_tolerance: true
  tolerances:
    min_bulk_density: 48.69
    cohesion: 500.0
    friction_angle: 1.5
  kc_transform: sqrt
  evaluations:
  - index: 0
    parameters:
      sliding_friction: 0.4
      rolling_friction: 0.375
      cohesion_energy_density: 450000.0
    measured:
      min_bulk_density: 1601.6506351051294
      cohesion: 8126.624033297231
      friction_angle: 40.93501427337729
    misfit: 132.4163824958012
    wall_time_s: 1918.028450650003
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1601.6506351051294
      cohesion: 8126.624033297231
      friction_angle: 40.93501427337729
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -0.43847535212303623
      cohesion: 11.453248066594462
      friction_angle: 1.023342848918195
    within_tolerance: false
    stage: initial
    unit:
    - 0.2500000000000001
    - 0.25000000000000006
    - 0.75
    failed: ''
  - index: 1
    parameters:
      sliding_friction: 0.6
      rolling_friction: 0.375
      cohesion_energy_density: 50000.0
    measured:
      min_bulk_density: 1575.2259289566548
      cohesion: 637.5876847846197
      friction_angle: 37.786894395386845
    misfit: 14.54361286414325
    wall_time_s: 1413.6090432670026
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1575.2259289566548
      cohesion: 637.5876847846197
      friction_angle: 37.786894395386845
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -0.9811885611695462
      cohesion: -3.52482463043076
      friction_angle: -1.075403736408769
    within_tolerance: false
    stage: initial
    unit:
    - 0.75
    - 0.25000000000000006
    - 0.25
    failed: ''
  - index: 2
    parameters:
      sliding_friction: 0.4
      rolling_friction: 0.525
      cohesion_energy_density: 50000.0
    measured:
      min_bulk_density: 1598.0024648847036
      cohesion: 829.2411045459644
      friction_angle: 37.267748260200285
    misfit: 12.153381017406655
    wall_time_s: 903.1169692129988
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1598.0024648847036
      cohesion: 829.2411045459644
      friction_angle: 37.267748260200285
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -0.5134018302587059
      cohesion: -3.1415177909080714
      friction_angle: -1.4215011598664755
    within_tolerance: false
    stage: initial
    unit:
    - 0.2500000000000001
    - 0.7500000000000001
    - 0.25
    failed: ''
  - index: 3
    parameters:
      sliding_friction: 0.6
      rolling_friction: 0.525
      cohesion_energy_density: 450000.0
    measured:
      min_bulk_density: 1549.6236873591367
      cohesion: 8719.362858471319
      friction_angle: 39.639718345756535
    misfit: 162.03400657357585
    wall_time_s: 2287.3922109990017
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1549.6236873591367
      cohesion: 8719.362858471319
      friction_angle: 39.639718345756535
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -1.5070099125254317
      cohesion: 12.638725716942638
      friction_angle: 0.15981223050435744
    within_tolerance: false
    stage: initial
    unit:
    - 0.75
    - 0.7500000000000001
    - 0.75
    failed: ''
  - index: 4
    parameters:
      sliding_friction: 0.5
      rolling_friction: 0.45
      cohesion_energy_density: 200000.0
    measured:
      min_bulk_density: 1584.4884770691162
      cohesion: 1792.7780892389649
      friction_angle: 44.51857627576456
    misfit: 13.744846955985485
    wall_time_s: 2715.2646284630027
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1584.4884770691162
      cohesion: 1792.7780892389649
      friction_angle: 44.51857627576456
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -0.7909534387119277
      cohesion: -1.2144438215220703
      friction_angle: 3.41238418384304
    within_tolerance: false
    stage: initial
    unit:
    - 0.5000000000000001
    - 0.5000000000000001
    - 0.5
    failed: ''
  - index: 5
    parameters:
      sliding_friction: 0.3
      rolling_friction: 0.543009
      cohesion_energy_density: 125221.0
    measured:
      min_bulk_density: 1639.0886589857719
      cohesion: 1441.1117290051475
      friction_angle: 36.55245618004913
    misfit: 7.390831510849094
    wall_time_s: 628.9320410270011
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1639.0886589857719
      cohesion: 1441.1117290051475
      friction_angle: 36.55245618004913
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: 0.33043045770737056
      cohesion: -1.917776541989705
      friction_angle: -1.8983625466339145
    within_tolerance: false
    stage: sequential
    unit:
    - 0.0
    - 0.8100299999999999
    - 0.3956339848900749
    failed: ''
  - index: 6
    parameters:
      sliding_friction: 0.528553
      rolling_friction: 0.325822
      cohesion_energy_density: 251353.0
    measured:
      min_bulk_density: 1598.5784691630151
      cohesion: 1964.523488537078
      friction_angle: 44.11241896265881
    misfit: 10.879863427480348
    wall_time_s: 571.9741599849949
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1598.5784691630151
      cohesion: 1964.523488537078
      friction_angle: 44.11241896265881
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: -0.5015717978431887
      cohesion: -0.870953022925844
      friction_angle: 3.1416126417725394
    within_tolerance: false
    stage: sequential
    unit:
    - 0.5713825000000002
    - 0.08607333333333338
    - 0.5605276531983057
    failed: ''
  - index: 7
    parameters:
      sliding_friction: 0.3
      rolling_friction: 0.448165
      cohesion_energy_density: 263484.0
    measured:
      min_bulk_density: 1655.5794918714644
      cohesion: 2766.827177549283
      friction_angle: 42.510992613464346
    misfit: 5.287426934822195
    wall_time_s: 621.4308909559986
    reused: false
    packings: 1
    settled: true
    measured_packings:
    - min_bulk_density: 1655.5794918714644
      cohesion: 2766.827177549283
      friction_angle: 42.510992613464346
    spread:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    std:
      min_bulk_density: 0.0
      cohesion: 0.0
      friction_angle: 0.0
    errors_in_tolerances:
      min_bulk_density: 0.669120802453571
      cohesion: 0.7336543550985661
      friction_angle: 2.073995075642898
    within_tolerance: false
    stage: sequential
    unit:
    - 0.0
    - 0.49388333333333334
    - 0.5738945896242619
    failed: ''
  - index: 8
    parameters:
      sliding_friction: 0.3
      rolling_friction: 0.462621
      cohesion_energy_density: 194426.0
    measured:
      min_bulk_density: 1645.1509268985462
      cohesion: 2204.5313403342607
      friction_angle: 38.33567156967693
    misfit: 0.8632649385540923
    wall_time_s: 638.6713098839973
    reused: false
    packings: 2
    settled: true
    measured_packings:
    - min_bulk_density: 1643.739952571989
      cohesion: 2055.854603960155
      friction_angle: 39.44689973758125
    - min_bulk_density: 1646.5619012251034
      cohesion: 2353.208076708366
      friction_angle: 37.22444340177261
    spread:
      min_bulk_density: 2.8219486531143048
      cohesion: 297.35347274821106
      friction_angle: 2.222456335808637
    std:
      min_bulk_density: 1.9954190287773692
      cohesion: 210.2606569896293
      friction_angle: 1.5715139459412941
    errors_in_tolerances:
      min_bulk_density: 0.45493791124555827
      cohesion: -0.3909373193314786
      friction_angle: -0.7095522868820439
    within_tolerance: true
    stage: sequential
    unit:
    - 0.0
    - 0.54207
    - 0.4929832654360592
    failed: ''
    confirmed_on_packings: 2
