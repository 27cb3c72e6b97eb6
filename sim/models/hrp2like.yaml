# Semantics of hrp2like.urdf and its standing start posture (the one place it is defined).
# The posture bends both legs symmetrically: hip_pitch = ankle_pitch = -a, knee = 2a, which keeps
# the soles flat and the trunk upright; a is chosen so that the CoM is 0.80 m above the ground.
urdf: hrp2like.urdf
left_foot: {sole_frame: l_sole, ankle_frame: l_foot, link: l_foot}
right_foot: {sole_frame: r_sole, ankle_frame: r_foot, link: r_foot}
trunk_frame: torso
imu_frame: imu_link
start_posture:
  l_hip_pitch: -0.383
  l_knee: 0.766
  l_ankle_pitch: -0.383
  r_hip_pitch: -0.383
  r_knee: 0.766
  r_ankle_pitch: -0.383
