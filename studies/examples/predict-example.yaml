# The DEM runs behind the example of `gslrun predict`: one lunar condition at
# the coarse `tiny` preset, its GSL Earth test (alpha = 9.81/1.635 = 6) and the
# direct lunar run it predicts, exported as the two files beside this one
# (predict-example-earth.csv, predict-example-moon.csv; `gslrun init DIR --from
# predict-example` copies all three). Made, in this file's folder, with
#   gslrun sweep THIS.yaml
#   gslrun export THIS.yaml --run "gsl w=1pi th=+0 s1" -o predict-example-earth.csv
#   gslrun export THIS.yaml --run "target w=1pi th=+0 s1" -o predict-example-moon.csv
# where THIS.yaml is this file, and predicted with
#   gslrun predict predict-example-earth.csv --study THIS.yaml --against predict-example-moon.csv
# A coarse scene (about 13 mm grains): the files show the format and the
# mapping, not the accuracy of the law.
name: predict-example
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
durations: {sink: 0.3, drive: 1.0}
fidelity: tiny
seeds: [1]
methods:
  gsl: {}
