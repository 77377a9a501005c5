format: smacfit/1
name: two cars braking side by side, two rest items (the posterior figures' test)
notes: >
  Two cars 10 m apart that never touch, each braking to a measured rest position: two impact
  speeds, each set by its own rest item, cheap to simulate. The HTML report's posterior
  histograms and corner plot are drawn from a short posterior of it (tests/report).
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    controls:
      brake: {all: [[0, 0.8]]}
  - id: V2
    mass: 1300
    yaw_inertia: 2100
    geometry: {length: 4.3, width: 1.7, cg_to_front: 1.9, wheelbase: 2.6, cg_to_front_axle: 1.1,
               track: 1.45}
    controls:
      brake: {all: [[0, 0.7]]}
start:
  V1: {x: 0, y: 0, heading: 0, speed: 12}
  V2: {x: 0, y: 10, heading: 0, speed: 9}
simulation:
  max_time: 10
evidence:
  rest:
    - {vehicle: V1, x: 11.6, y: 0, heading: 0, sigma: {position: 0.3, heading: 2}}
    - {vehicle: V2, x: 7.4, y: 10, heading: 0, sigma: {position: 0.3, heading: 2}}
fit:
  unknowns:
    - {name: V1.speed, min: 0, max: 40}
    - {name: V2.speed, min: 0, max: 40}
  starts: 4
  model_uncertainty: {nuisance: none}
