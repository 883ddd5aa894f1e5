# /robot/extra_observation: the mjData fields beyond joint states and root odometry that a problem
# observes (ProblemInfo::extra_obs_fields; MO-Humanoid-v2: cinert, cvel, qfrc_actuator, cfrc_ext),
# each whole and in MuJoCo's layout, stamped like the joint state of the same instant.
Header header
string[] fields             # field names, e.g. cinert
uint32[] sizes              # values per field (cinert: 10 x nbody)
float64[] data              # the fields' values concatenated in the order of `fields`
