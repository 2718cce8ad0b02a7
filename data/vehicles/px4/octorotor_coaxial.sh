#!/bin/sh
# Octorotor coaxial (X8) as a PX4 airframe script (written for ftalloc's PX4 importer tests).
#
# Geometry: PX4 airframe 12001 (Generic 10" Octo coaxial geometry, ROMFS/px4fmu_common/init.d/
# airframes/12001_octo_cox): four arms at (+/-0.35, +/-0.35) m, rotors 0-3 the upper ring
# (z = -0.05 m, FRD) and 4-7 the lower one (z = +0.05 m); on each arm the two rotors spin in
# opposite directions (KM +0.05 CCW, -0.05 CW). CT, AX, AY, AZ left to PX4's defaults
# (6.5, 0, 0, -1). Arms: front right rotors 0 (CCW) and 5 (CW), front left 1 (CW) and 4 (CCW),
# rear left 2 (CCW) and 7 (CW), rear right 3 (CW) and 6 (CCW).

. ${R}etc/init.d/rc.mc_defaults

param set-default MAV_TYPE 14
set MIXER skip

param set-default CA_ROTOR_COUNT 8
param set-default CA_ROTOR0_PX 0.35
param set-default CA_ROTOR0_PY 0.35
param set-default CA_ROTOR0_PZ -0.05
param set-default CA_ROTOR1_PX 0.35
param set-default CA_ROTOR1_PY -0.35
param set-default CA_ROTOR1_PZ -0.05
param set-default CA_ROTOR1_KM -0.05
param set-default CA_ROTOR2_PX -0.35
param set-default CA_ROTOR2_PY -0.35
param set-default CA_ROTOR2_PZ -0.05
param set-default CA_ROTOR3_PX -0.35
param set-default CA_ROTOR3_PY 0.35
param set-default CA_ROTOR3_PZ -0.05
param set-default CA_ROTOR3_KM -0.05
param set-default CA_ROTOR4_PX 0.35
param set-default CA_ROTOR4_PY -0.35
param set-default CA_ROTOR4_PZ 0.05
param set-default CA_ROTOR5_PX 0.35
param set-default CA_ROTOR5_PY 0.35
param set-default CA_ROTOR5_PZ 0.05
param set-default CA_ROTOR5_KM -0.05
param set-default CA_ROTOR6_PX -0.35
param set-default CA_ROTOR6_PY 0.35
param set-default CA_ROTOR6_PZ 0.05
param set-default CA_ROTOR7_PX -0.35
param set-default CA_ROTOR7_PY -0.35
param set-default CA_ROTOR7_PZ 0.05
param set-default CA_ROTOR7_KM -0.05
