# Rolling-element bearings by catalogue name, for `rotor-vib diagnose --bearing NAME` and
# scripts/cwru_benchmark.py: the geometry their defect frequencies follow from
# (model/supports/ball_bearing.kinematic_ratios). Checked on load (analysis/bearings.py).
#
# The two of the Case Western Reserve University bearing rig, as its documentation gives them
# (inches there): SKF 6205-2RS JEM at the drive end (ball 0.3126 in, pitch 1.537 in) and
# SKF 6203-2RS JEM at the fan end (ball 0.2656 in, pitch 1.122 in). Orders: drive end BPFI 5.4152,
# BPFO 3.5848, FTF 0.3983, BSF 2.3568; fan end BPFI 4.9469, BPFO 3.0530, FTF 0.3817, BSF 1.9937.
SKF-6205:
  balls: 9
  ball_diameter_mm: 7.940
  pitch_diameter_mm: 39.040
  contact_angle_deg: 0.0
SKF-6203:
  balls: 8
  ball_diameter_mm: 6.746
  pitch_diameter_mm: 28.499
  contact_angle_deg: 0.0
