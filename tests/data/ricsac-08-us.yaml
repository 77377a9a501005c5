format: smacfit/1
name: RICSAC 8 written in US units (ft, in, mph, lb)
notes: >
  cases/ricsac-08.yaml rewritten in US customary units, each value rounded as a US report would
  write it (so its numbers differ slightly from the SI case's). It has no `units` key: the text
  outputs are in US units because the case writes its lengths in feet (cases/case-format.md,
  "Display units"). Used by tests/cli/units_cli_test.cpp.
vehicles:
  - id: V1
    mass: "4478 lb"
    yaw_inertia: "3613 lb ft s^2"
    geometry: {length: "17.75 ft", width: "6.43 ft", cg_to_front: "8.23 ft", wheelbase: "116 in",
               cg_to_front_axle: "4.36 ft", track: "5.09 ft"}
    structure:
      crash3:
        front: {A: "356 lbf/in", B: "33.4 lbf/in^2"}
      restitution: normal
  - id: V2
    mass: "4709 lbs"
    yaw_inertia: "3800 lb ft s^2"
    geometry: {length: "17.75 ft", width: "6.43 ft", cg_to_front: "8.23 ft", wheelbase: "116 in",
               cg_to_front_axle: "4.36 ft", track: "5.09 ft"}
    structure:
      crash3:
        right: {A: "143 lbf/in", B: "50.8 lbf/in^2"}
      restitution: normal
start:
  V1: {x: "0 ft", y: "0 ft", heading: 0, speed: "20.6 mph"}
  V2: {x: "12.0 ft", y: "-1.38 ft", heading: 90, speed: "20.6 mi/h"}
simulation:
  max_time: 1.0
evidence:
  crush:
    - {vehicle: V1, side: front, width: "72.8 in", offset: "0 in",
       depths: ["2.8 in", "3.5 in", "0 in", "0 in", "0 in", "0 in"], pdof: -30}
    - {vehicle: V2, side: right, width: "84.6 in", offset: "15 in",
       depths: ["6.3 in", "8.3 in", "9.1 in", "5.9 in", "4.3 in", "0.8 in"], pdof: 60}
  departure:
    - {vehicle: V1, direction: 50, speed: "10.1 mph", yaw_rate: 114}
    - {vehicle: V2, direction: 56, speed: "15.7 mph", yaw_rate: 17.8}
fit:
  unknowns:
    - {name: V1.speed, min: "0 mph", max: "67 mph"}
    - {name: V2.speed, min: "0 mph", max: "67 mph"}
  optimizer: auto
  starts: 4
  random_seed: 1
