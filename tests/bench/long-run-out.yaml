format: smacfit/1
name: Long run-out, a car coasting to rest on rolling resistance
notes: >
  Benchmark case (not a reconstruction): a mid-size car released at 10 m/s with a slight
  constant steer rolls, unbraked, on a circle of about 300 m radius until its rolling resistance
  (0.01 of the tire load, the default) has taken all its speed: about 100 s of simulated time at
  the trajectory step of 0.01 s. tests/bench/engine_bench.cpp runs it in process; `smacfit
  simulate` on this file gives the cost of the whole program for the same run.

surface:
  friction: 0.75

vehicles:
  - id: V1
    description: mid-size car (typical values)
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    controls:
      steer: [[0, 0.5]]

start:
  V1: {x: 0, y: 0, heading: 0, speed: 10}

simulation:
  max_time: 150
  dt: {trajectory: 0.01, collision: 0.001, separation: 0.005}
