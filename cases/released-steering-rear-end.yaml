format: smacfit/1
name: Angled rear-end impact, struck car with released steering (illustrative)
notes: >
  Illustrative case, not a staged test: the released-steering angled rear-ender that SMAC-87's
  steer degree of freedom was made for (the seed's RICSAC 4 illustration). A mid-size sedan at
  20 m/s, braking from 0.3 s, strikes the left rear of a compact car moving at 5 m/s at a 20 deg
  angle; nobody holds the compact car's wheel (its driver is incapacitated and does not brake),
  so its steering is released from the first contact (core/extensions.md, mode from_contact;
  the m-smac sample steering system: inertia 500 lb s^2 in at the road wheels, Coulomb friction
  1000 lb in, stops at 25 deg, pneumatic trail 1.5 in). During the spin the front tires'
  aligning torque (their side force times the pneumatic trail, which changes side when a wheel
  rolls backwards) steers the wheels toward their direction of travel, up to the stop. Run it
  with and without the steering block to see the effect: with the steering held straight the
  struck car turns half a turn and rolls on backwards for more than 100 m (rolling resistance
  only); released, its wheels end at the 25 deg stop and the car rolls on in tight circles
  (heading -578 deg and 52 m of path after 15 s, still moving). The striking sedan has the
  post-impact weight transfer on (core/extensions.md; pitch mode 1.2 Hz, damping ratio 0.3,
  collision force 0.2 m below its CG): its frontal impact moves up to 5.4 kN from its rear axle
  to the front (rear axle 7.1 kN static, 1.8 kN at 0.11 s), its locked rear wheels lose grip,
  and it ends at a heading of 51 deg instead of 36 deg without the transfer. Vehicle data are
  typical values for the classes (ASSUMED), CRASH3 stiffness of the EDCRASH default classes.
  No evidence: this case is for `smacfit simulate`.
vehicles:
  - id: V1
    description: striking mid-size sedan (front damage)
    mass: 1700
    yaw_inertia: 3000
    geometry: {length: 4.9, width: 1.83, cg_to_front: 2.3, wheelbase: 2.8, cg_to_front_axle: 1.2, track: 1.55}
    structure: {crash3: {front: {A: "624 N/cm", B: "23 N/cm^2"}}}
    controls:
      brake: {all: [[0, 0], [0.3, 1.0]]}
    weight_transfer: {arm: 0.2, frequency: 1.2 Hz, damping_ratio: 0.3}
  - id: V2
    description: struck compact car (rear damage), nobody at the wheel
    mass: 1250
    yaw_inertia: 1900
    geometry: {length: 4.3, width: 1.70, cg_to_front: 1.9, wheelbase: 2.55, cg_to_front_axle: 1.0, track: 1.45}
    structure: {crash3: {rear: {A: "540 N/cm", B: "35 N/cm^2"}}}
    steering: {mode: from_contact}
start:
  V1: {x: -4.1, y: -1.2, heading: 20, speed: 20}
  V2: {x: 0, y: 0, heading: 0, speed: 5}
simulation:
  max_time: 15
