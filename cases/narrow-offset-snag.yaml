format: smacfit/1
name: Narrow-offset frontal with interlocked corners (impulsive constraint, illustrative)
notes: >
  Illustrative case, not a staged test: the configuration SMAC-87's generalised SNAG was made
  for (the seed's Figure 3). Two mid-size sedans meet head-on at 12 m/s each with 0.45 m of
  overlap at their left front corners. Without a constraint the corners crush and slide past
  each other: the impulse is oblique, its sideways part acts 2.1 m ahead of V1's CG and V1 turns
  clockwise, and both cars roll on past each other (delta-V 4.3 m/s; heading +3.6 deg after
  10 s, still rolling: nobody brakes in this illustration). When the structures interlock (a
  wheel and a rail hooked behind each other's bumper once the corners have crushed in), they
  cannot slide apart: the impulsive constraint below holds V1's front corner to the coincident
  point of V2 from 0.04 s (23 ms after the first contact, when the corners have crushed about
  0.3 m) until it tears after delivering 15,000 N s (core/extensions.md). The closing speed is
  then stopped at the corner and V1 turns counter-clockwise instead: at rest after 3.5 s at a
  heading of -28 deg, with a delta-V of 11.9 m/s instead of 4.3 m/s. The constraint absorbs
  159 kJ, the radial vectors' crush 29 kJ: in this model the work of tearing the interlocked
  structures is the constraint's, not the crush profile's. Run it with and without the
  constraints block to see the reversal. The constraint's form and magnitudes are assumptions
  of the reconstruction and must be stated with its results (the summary and the report list
  them): a point constraint at V1 (2.1, -0.675) m, stiffness 5e6 N/m, damping 5e4 N s/m,
  capacity 15,000 N s, no angular part. Vehicle data are typical mid-size values (ASSUMED);
  crush stiffness 100 lb/in^2 on every side.
vehicles:
  - id: V1
    description: mid-size sedan, left front corner damage
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    structure: {kv: "100 lb/in^2"}
  - id: V2
    description: mid-size sedan, left front corner damage
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    structure: {kv: "100 lb/in^2"}
start:
  V1: {x: -2.3, y: 0, heading: 0, speed: 12}
  V2: {x: 2.3, y: -1.35, heading: 180, speed: 12}
constraints:
  - name: interlocked left front corners
    between: [V1, V2]
    point: [2.1, -0.675]
    start: 0.04
    duration: 0.1
    linear: {stiffness: "5e6 N/m", damping: "5e4 N s/m", max_impulse: "15000 N s"}
simulation:
  max_time: 10
