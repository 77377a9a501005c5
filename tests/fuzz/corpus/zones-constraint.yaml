format: smacfit/1
name: zones and a constraint
surface:
  friction: 0.7
  zones:
    - {name: gravel, friction: 0.4, polygon: [[5, -5], [30, -5], [30, 5]]}
    - {name: ice, friction: 0.1, half_plane: {through: [[0, 4], [10, 4]], side: right}}
vehicles:
  - id: V1
    mass: 1600
    yaw_inertia: 2800
    geometry: {length: 4.7, width: 1.8, cg_to_front: 2.2, wheelbase: 2.8,
               cg_to_front_axle: 1.25, track_front: 1.55, track_rear: 1.5}
    structure: {kv: {front: "60 lb/in^2", rear: "40 lb/in^2"}, restitution: {c0: 0.1, c1: 1, c2: 2}}
    steering: {mode: from_contact}
    weight_transfer: {arm: 0.2}
  - id: V2
    mass: 1200
    yaw_inertia: 1900
    geometry: {length: 4.2, width: 1.7, cg_to_front: 2.0, wheelbase: 2.5,
               cg_to_front_axle: 1.1, track: 1.45}
    structure: {crash3: {left: {A: "250 N/cm", B: "40 N/cm^2"}}}
start:
  V1: {x: 0, y: 0, speed: 14}
  V2: {x: 4.4, y: -2.0, heading: 90, speed: 8}
constraints:
  - {between: [V1, V2], point: [2.3, 0.5], duration: 0.05,
     linear: {stiffness: "5000 lb/in", max_impulse: "2000 lb s"}}
fit:
  unknowns:
    - {name: V1.speed, min: 5, max: 25}
    - {name: V2.heading, within: 5}
  starts: 2
evidence:
  rest:
    - {vehicle: V1, x: 9, y: 3}
  delta_v:
    - {vehicle: V2, value: 6}
