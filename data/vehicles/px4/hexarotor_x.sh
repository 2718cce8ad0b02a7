#!/bin/sh
# Hexarotor X as a PX4 airframe script (written for ftalloc's PX4 importer tests).
#
# Geometry: PX4 airframe 6001 (Generic Hexarotor x geometry), motor numbering and spin as the PX4
# User Guide's Airframes Reference draws "Hexarotor x": motor 1 right (90 deg from the nose) CW,
# 2 left (270) CCW, 3 front left (330) CW, 4 rear right (150) CCW, 5 front right (30) CCW,
# 6 rear left (210) CW. Arms 0.275 m (550 mm frame); KM +0.05 for CCW, -0.05 for CW; CT 9 N
# at full command (assumed); PZ, AX, AY, AZ left to PX4's defaults (0, 0, 0, -1).
# Positions: (0.275 cos a, 0.275 sin a) in PX4's FRD body frame, a clockwise from the nose.

. ${R}etc/init.d/rc.mc_defaults

param set-default MAV_TYPE 13
param set-default CA_AIRFRAME 0
param set-default CA_ROTOR_COUNT 6

param set-default CA_ROTOR0_PX 0
param set-default CA_ROTOR0_PY 0.275
param set-default CA_ROTOR0_KM -0.05
param set-default CA_ROTOR1_PX 0
param set-default CA_ROTOR1_PY -0.275
param set-default CA_ROTOR1_KM 0.05
param set-default CA_ROTOR2_PX 0.238156
param set-default CA_ROTOR2_PY -0.1375
param set-default CA_ROTOR2_KM -0.05
param set-default CA_ROTOR3_PX -0.238156
param set-default CA_ROTOR3_PY 0.1375
param set-default CA_ROTOR3_KM 0.05
param set-default CA_ROTOR4_PX 0.238156
param set-default CA_ROTOR4_PY 0.1375
param set-default CA_ROTOR4_KM 0.05
param set-default CA_ROTOR5_PX -0.238156
param set-default CA_ROTOR5_PY -0.1375
param set-default CA_ROTOR5_KM -0.05

param set CA_ROTOR0_CT 9
param set CA_ROTOR1_CT 9
param set CA_ROTOR2_CT 9
param set CA_ROTOR3_CT 9
param set CA_ROTOR4_CT 9
param set CA_ROTOR5_CT 9
