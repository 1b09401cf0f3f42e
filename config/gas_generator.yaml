# The gas-generator rotor of the seed paper (Sections 2.2 and 4, appendix tables A.1 and A.2):
# a disc-drum structure on a central tie rod, two disk stages, a centrifugal impeller (two disks),
# a two-stage gas turbine, supported at both ends by ball bearings in squeeze-film dampers with
# squirrel-cage centering springs (eqs. 10-11).
#
# Lengths in mm here (the loader converts to SI); every other quantity is SI with its unit in the key.
#
# Reading of the appendix tables. Their headers say R_in / R_out, but read as radii the journal
# (sections 2-3 and 20-21) would be 91-99 mm across and could not carry the 46 mm and 50 mm inner
# races of the bearings, and the impeller tip (section 13, 133.3) would run at
# pi * 0.2666 m * 750 rev/s = 628 m/s at 45000 rpm, beyond what a steel impeller survives. Read as
# diameters, the journals (45.54 and 49.5 mm) fit the races (46 and 50 mm), the tip runs at 314 m/s,
# and the disc-drum and tie rod weigh about 10 kg in steel. So every number is a DIAMETER.
#
# Tie rod (table A.2, 403.35 mm long) against the disc-drum sections 5-19 (413.64 mm): its first two
# sections equal disc sections 5 and 6 in length and its last three (19.8, 19.8, 34.65) equal disc
# sections 17-19, so it spans sections 5-19 and the 10.29 mm difference goes at one end. We end it with
# section 19 (start z = 504.73 - 403.35 = 101.38 mm): then its last three sections lie exactly on disc
# sections 17-19, and every tie-rod section lies inside the bore around it (but for 0.2 mm, table
# rounding: the 68 mm collar, tie-rod section 10, starts 0.2 mm before the 42.5 mm bore of disc section
# 14 gives way to the 74 mm bore of section 15). Started at the start of section 5 instead, that collar
# would sit wholly inside the 42.5 mm bore of disc section 14: impossible.
# The tie rod shares the nodes of the disc-drum (coaxial layers).
#
# Node grid: the union of both layers' section ends, with tie-rod ends that fall within 0.25 mm of a
# disc-drum end merged into it (the 0.2 mm offsets come from the tables' rounding and would otherwise
# add seven 0.2 mm elements): 27 nodes, 0-based. The paper's node 6, counted along the disc-drum
# (1-based: the end of disc section 5, z = 109.31 mm), is where disk 1, the unbalance and the
# response node are (Section 4); in our grid, with the tie rod's first node at 101.38 mm before it,
# that is node 6.

name: gas_generator

materials:
  # The paper gives no material; structural steel, E 2.06e11 Pa, nu 0.3, rho 7850 kg/m3.
  steel: {E_Pa: 2.06e11, nu: 0.3, rho_kg_m3: 7850.0}

layers:
  - name: disc_drum            # table A.1
    material: steel
    start_z_mm: 0.0
    sections:
      - {length_mm: 34.65, inner_diameter_mm: 34.5, outer_diameter_mm: 42.57}    # 1
      - {length_mm: 10.89, inner_diameter_mm: 34.5, outer_diameter_mm: 45.54}    # 2  left journal
      - {length_mm: 19.31, inner_diameter_mm: 34.5, outer_diameter_mm: 45.54}    # 3  left journal
      - {length_mm: 26.24, inner_diameter_mm: 34.5, outer_diameter_mm: 50.49}    # 4
      - {length_mm: 18.22, inner_diameter_mm: 52.0, outer_diameter_mm: 59.4}     # 5
      - {length_mm: 22.87, inner_diameter_mm: 60.0, outer_diameter_mm: 66.33}    # 6
      - {length_mm: 30.69, inner_diameter_mm: 77.0, outer_diameter_mm: 83.16}    # 7
      - {length_mm: 22.87, inner_diameter_mm: 60.0, outer_diameter_mm: 66.33}    # 8
      - {length_mm: 25.74, inner_diameter_mm: 100.0, outer_diameter_mm: 109.9}   # 9
      - {length_mm: 23.27, inner_diameter_mm: 100.0, outer_diameter_mm: 107.9}   # 10
      - {length_mm: 36.14, inner_diameter_mm: 92.0, outer_diameter_mm: 99.99}    # 11
      - {length_mm: 43.07, inner_diameter_mm: 93.0, outer_diameter_mm: 111.9}    # 12 impeller
      - {length_mm: 25.74, inner_diameter_mm: 42.5, outer_diameter_mm: 133.3}    # 13 impeller (tip)
      - {length_mm: 17.62, inner_diameter_mm: 42.5, outer_diameter_mm: 90.09}    # 14
      - {length_mm: 36.53, inner_diameter_mm: 74.0, outer_diameter_mm: 90.09}    # 15
      - {length_mm: 36.63, inner_diameter_mm: 85.0, outer_diameter_mm: 92.07}    # 16
      - {length_mm: 19.8, inner_diameter_mm: 42.4, outer_diameter_mm: 75.44}     # 17 turbine stage 1 hub
      - {length_mm: 19.8, inner_diameter_mm: 42.4, outer_diameter_mm: 79.2}      # 18 turbine stage 2 hub
      - {length_mm: 34.65, inner_diameter_mm: 42.4, outer_diameter_mm: 54.45}    # 19
      - {length_mm: 16.83, inner_diameter_mm: 34.5, outer_diameter_mm: 49.5}     # 20 right journal
      - {length_mm: 21.38, inner_diameter_mm: 34.5, outer_diameter_mm: 49.5}     # 21 right journal
  - name: tie_rod              # table A.2, ending with disc section 19 (see the header)
    material: steel
    start_z_mm: 101.38
    sections:
      - {length_mm: 18.22, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 22.87, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 43.07, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 25.74, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 23.27, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 36.14, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 43.07, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 25.74, inner_diameter_mm: 36.9, outer_diameter_mm: 40.0}
      - {length_mm: 17.62, inner_diameter_mm: 34.5, outer_diameter_mm: 42.5}
      - {length_mm: 4.95, inner_diameter_mm: 34.5, outer_diameter_mm: 68.0}
      - {length_mm: 40.29, inner_diameter_mm: 34.5, outer_diameter_mm: 52.0}
      - {length_mm: 28.12, inner_diameter_mm: 34.5, outer_diameter_mm: 37.7}
      - {length_mm: 19.8, inner_diameter_mm: 34.5, outer_diameter_mm: 37.7}
      - {length_mm: 19.8, inner_diameter_mm: 34.5, outer_diameter_mm: 37.7}
      - {length_mm: 34.65, inner_diameter_mm: 34.5, outer_diameter_mm: 38.0}

stations:                      # z in mm; all are disc-drum section ends
  bearing_left: 45.54          # between sections 2 and 3, whose 45.54 mm fits the 46 mm inner race
  disk1: 109.31                # paper node 6 (our node 6): first compressor stage, unbalance, response
  disk2: 162.87                # second compressor stage, end of section 7
  impeller_front: 313.96       # the impeller "divided into two disks" (Sec. 2): sections 12/13
  impeller_rear: 339.70        #   ... and 13/14
  turbine1: 450.28             # gas turbine stages on the hubs of sections 17 and 18
  turbine2: 470.08
  bearing_right: 521.56        # between sections 20 and 21, whose 49.5 mm fits the 50 mm inner race

# Lumped disks (blades, rims and vanes that the beam sections do not carry). The paper gives no
# values; each is a steel annulus from the section's outer diameter to the blade-tip diameter of a
# small turboshaft, with an effective width chosen so that the bladed row's mass is that of a
# stage of this size (0.3-1.6 kg): inertias follow from the annulus (Jp = m (Do^2 + Di^2) / 8,
# Jd = Jp / 2 + m w^2 / 12). They add 5.4 kg to the 10 kg of the sections.
disks:
  - name: disk1
    at: disk1
    geometry: {inner_diameter_mm: 59.4, outer_diameter_mm: 150.0, width_mm: 8.0}
  - name: disk2
    at: disk2
    geometry: {inner_diameter_mm: 83.16, outer_diameter_mm: 150.0, width_mm: 8.0}
  - name: impeller_front
    at: impeller_front
    geometry: {inner_diameter_mm: 111.9, outer_diameter_mm: 133.3, width_mm: 10.0}
  - name: impeller_rear
    at: impeller_rear
    geometry: {inner_diameter_mm: 90.09, outer_diameter_mm: 133.3, width_mm: 10.0}
  - name: turbine1
    at: turbine1
    geometry: {inner_diameter_mm: 75.44, outer_diameter_mm: 180.0, width_mm: 10.0}
  - name: turbine2
    at: turbine2
    geometry: {inner_diameter_mm: 79.2, outer_diameter_mm: 180.0, width_mm: 10.0}

# Supports (eqs. 10-11): journal -- ball bearing -- damper ring -- squirrel cage + SFD -- casing.
supports:
  - name: left
    at: bearing_left
    # m_sl: bearing outer ring (73.7 -> 79.7 mm, about 15 mm wide: 0.085 kg) plus the moving end of the
    # squirrel cage (about as much again). Not given in the paper.
    ring_mass_kg: 0.2
    centering_stiffness_N_m: 1.7e7               # paper, Sec. 2.2
    # Linear analyses only: the SFD at the centre, short-bearing pi-film: c = pi mu R L^3 / (2 C^3)
    # = pi * 0.015 * 0.03985 * 0.011^3 / (2 * 0.0002^3) = 156 N s/m. The transient model uses eqs. 16-17.
    damping_N_s_m: 156.0
    ball_bearing:
      n_balls: 17                                # paper
      radial_clearance_mm: 0.02                  # paper
      inner_race_diameter_mm: 46.0               # paper
      outer_race_diameter_mm: 73.7               # paper
      # Linear analyses and Rayleigh damping only. A ball bearing of this size loaded by its share of
      # the rotor's weight and unbalance is of order 1e8 N/m (Harris, Rolling Bearing Analysis); in series
      # with the 1.7e7 N/m cage it changes the support stiffness by 15 %.
      linearised_stiffness_N_m: 1.0e8
    squeeze_film_damper:
      radial_clearance_mm: 0.2                   # paper
      diameter_mm: 79.7                          # paper
      length_mm: 11.0                            # paper ("oil film width")
      viscosity_Pa_s: 0.015                      # aero-engine oil (MIL-PRF-23699) near 100 C
      cavitation: pi
    # The casing (pedestal) at this bearing, used with `casing_model: flexible` (below); the paper's
    # casing is rigid. Not from the paper: a small turboshaft's bearing housing, support cone and
    # the part of the outer casing that moves with them. Modelled as a mass on a mount per axis,
    # the foundation model of Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines (CUP
    # 2010), ch. 5; Sawalhi & Randall (MSSP 22, 2008) use the same pedestal DOF under their bearing.
    casing:
      # housing and cone ~2.5 kg (steel, 100 mm bore, 40 mm wide) + a 250 mm x 3 mm x 150 mm
      # titanium casing band (pi * 0.25 * 0.003 * 0.15 * 4500 = 1.6 kg)
      mass_kg: 4.0
      # the casing's own mode on its mount at 1.1 kHz (sqrt(2e8 / 4) / 2 pi), an order above the
      # rotor's first criticals and below the 2-12 kHz band bearing impacts excite
      stiffness_N_m: 2.0e8
      damping_N_s_m: 1130.0                      # 2 % of critical (2 * 0.02 * sqrt(2e8 * 4)), bolted
  - name: right
    at: bearing_right
    ring_mass_kg: 0.2                            # as the left one (73.4 mm outer race)
    centering_stiffness_N_m: 2.55e7              # paper
    damping_N_s_m: 152.0                         # pi * 0.015 * 0.03875 * 0.011^3 / (2 * 0.0002^3)
    ball_bearing:
      n_balls: 18
      radial_clearance_mm: 0.02
      inner_race_diameter_mm: 50.0
      outer_race_diameter_mm: 73.4
      linearised_stiffness_N_m: 1.0e8
    squeeze_film_damper:
      radial_clearance_mm: 0.2
      diameter_mm: 77.5
      length_mm: 11.0
      viscosity_Pa_s: 0.015
      cavitation: pi
    casing: {mass_kg: 4.0, stiffness_N_m: 2.0e8, damping_N_s_m: 1130.0}   # as the left one

# The outer casing between the two bearing planes (476 mm apart): a titanium shell of 250 mm and
# 3 mm wall, EI = E pi r^3 t = 1.1e11 * pi * 0.125^3 * 0.003 = 2.0e6 N m^2, as a spring between the
# two casings of 12 EI / L^3 = 2.3e8 N/m (a beam with its ends' slopes held); 2 % damping.
casing_links:
  - {between: [left, right], stiffness_N_m: 2.3e8, damping_N_s_m: 600.0}
# rigid: the paper's rotor (every analysis of the paper reproduced here); flexible: the casings
# above (casing accelerometers need them: `rotor-vib` and the node take it as an option)
casing_model: rigid

# Rayleigh damping (eqs. 13-14) from the first two distinct natural frequencies of the non-rotating
# rotor with the bearings at linearised_stiffness_N_m. The paper gives no ratios; 2 % is usual for a
# built-up (bolted, tie-rod) aero-engine rotor.
damping:
  rayleigh: {modes: [1, 2], ratios: [0.02, 0.02]}

unbalance:
  - {at: disk1, magnitude_kg_m: 2.0e-4, phase_deg: 0.0}   # paper, Sec. 4

response: [disk1, bearing_left, bearing_right]

element_options:
  grid_merge_tolerance_mm: 0.25    # see the header

