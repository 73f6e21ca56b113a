# The DEM runs behind the shipped example of `gslrun predict`
# (studies/examples/predict-example-earth.csv, -moon.csv): one lunar
# condition at the coarse `tiny` preset, its GSL Earth test (alpha = 9.81/1.635
# = 6) and the direct lunar run it predicts. Made with
#   gslrun sweep studies/examples/predict-example.yaml
#   gslrun export studies/examples/predict-example.yaml --run "gsl w=1pi th=+0 s1" -o studies/examples/predict-example-earth.csv
#   gslrun export studies/examples/predict-example.yaml --run "target w=1pi th=+0 s1" -o studies/examples/predict-example-moon.csv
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
