format: smacfit/1
name: one car braking
vehicles:
  - id: V1
    mass: "3000 lb"
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7,
               cg_to_front_axle: 1.2, track: 1.5}
    controls:
      brake: {all: [[0, 0], [0.2, 1]]}
      steer: [[0, 0], [0.5, 5]]
start:
  V1: {speed: "30 mph", heading: 10}
simulation:
  max_time: 3
evidence:
  rest:
    - {vehicle: V1, x: 12, y: 2, heading: 15}
