format: smacfit/1
name: RICSAC 1, 60 degree front-to-side (Chevelle into Pinto), about 20 mph each
notes: >
  Staged collision RICSAC 1 (Calspan for NHTSA, 1977-78). Data from the project's RICSAC file:
  masses, yaw inertias, crush profiles and CRASH3 stiffness from Neades 2011 App. D (as supplied
  with the EDCRASH sample data); impact speeds 8.8 / 8.8 m/s (Neades Table 7.1); post-impact
  directions of travel 17 / 67 deg (Neades Table 5.9). ASSUMED (not in the public record):
  length, width and CG-to-front are EDCRASH size-class defaults, not the cars' own; wheelbases
  are the manufacturers' published figures (Chevelle sedan 116 in, Pinto 94.2 in); the CG is
  taken at 45 % of the wheelbase behind the front axle for both cars; tracks 1.55 m and 1.40 m;
  cornering stiffness default (0.165 x load per degree); no braking or steering (the cars were
  towed and released about one car length before impact); the impact configuration in the scene
  frame is reconstructed from the impact angles (V2 heading 120 deg, i.e. the axes 60 deg apart,
  V2 crossing from V1's left) and the damage offsets (V1 front, 0.36 m right of centre; V2 right
  side, 0.55 m forward of the wheelbase midpoint). Rest positions are not in the public record.
  Departure speeds and yaw rates: the separation velocities of Vossou 2018 Table 1 (Brach frame:
  vehicle 1 moving along -x, angles counter-clockwise) mapped into this scene frame by X = -x,
  Y = +y, yaw rate = -omega, which gives V1 4.47 m/s at 32.7 deg, +90 deg/s (clockwise) and V2
  5.57 m/s at 68.2 deg, 0 deg/s; the departure items keep the measured directions (17 and 67
  deg) with Vossou's speed magnitudes and yaw rates (the RICSAC reports say the separation
  velocities are contaminated by rotation between impact and separation).
  Fit (added for `smacfit fit`, tests/validation.md): the unknowns are both impact speeds, 0-30
  m/s (wide for tests run at about 20 mph); everything else is as given above. The evidence is
  the two crush profiles and the two departures (direction, speed, yaw rate) with the case
  format's default sigmas (crush 0.05 m, direction 5 deg, speed 1.5 m/s, yaw rate 30 deg/s):
  ASSUMED, the measurement uncertainties are not published. Not used as evidence: the measured
  delta-V (the quantity a reconstruction is judged by; tests/validation.md runs it as a variant)
  and rest positions (not public).
vehicles:
  - id: V1
    description: 1974 Chevrolet Chevelle Malibu (striking, front damage)
    mass: 2096
    yaw_inertia: 5054
    geometry: {length: 5.41, width: 1.96, cg_to_front: 2.51, wheelbase: "116 in",
               cg_to_front_axle: 1.33, track: 1.55}
    structure:
      crash3:
        front: {A: "624 N/cm", B: "23 N/cm^2"}
      restitution: normal
  - id: V2
    description: 1974 Ford Pinto (struck, right side damage)
    mass: 1398
    yaw_inertia: 2659
    geometry: {length: 4.44, width: 1.71, cg_to_front: 2.12, wheelbase: "94.2 in",
               cg_to_front_axle: 1.08, track: 1.40}
    structure:
      crash3:
        right: {A: "246 N/cm", B: "46 N/cm^2"}
      restitution: normal
start:
  V1: {x: 0, y: 0, heading: 0, speed: 8.8}
  V2: {x: 3.89, y: 0.28, heading: 120, speed: 8.8}
simulation:
  max_time: 1.0
evidence:
  crush:
    - {vehicle: V1, side: front, width: 1.17, offset: 0.36,
       depths: [0.10, 0.14, 0.18, 0.26, 0.31, 0.38], pdof: -30}
    - {vehicle: V2, side: right, width: 2.88, offset: 0.55,
       depths: [0.01, 0.30, 0.27, 0.30, 0.23, 0.10], pdof: 30}
  departure:
    - {vehicle: V1, direction: 17, speed: 4.47, yaw_rate: 90}
    - {vehicle: V2, direction: 67, speed: 5.57, yaw_rate: 0}
fit:
  unknowns:
    - {name: V1.speed, min: 0, max: 30}
    - {name: V2.speed, min: 0, max: 30}
  optimizer: auto
  starts: 16
  random_seed: 1
