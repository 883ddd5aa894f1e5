# policy_node ~active (latched): the policy that drives the robot now and where it sits on the front.
Header header               # when the switch was made
string problem              # registry name, e.g. MO-HalfCheetah-v2
string run                  # the run folder the policy set was loaded from
string chosen_by            # "weight" or "objectives"
float64[] request           # the requested weight or objective target (obj_dim entries)
bool interpolated           # a blend of corner_ids on the continuous front (else an archived policy)
bool between_families       # interpolated: the request fell between families (hard switch to the top corner)
uint64 policy_id            # archived: its id; interpolated: the corner of largest coefficient
uint64[] corner_ids         # interpolated: the archived policies at the element's corners
float64[] coefficients      # their barycentric coefficients (sum 1)
int32[] corner_families     # their families
int32 family                # the element's family (-1 between families); archived: -1
float64[] objectives        # archived: the objectives of the archive; interpolated: the predicted front point
string objectives_kind      # "archived" or "predicted"
uint64 step                 # control steps taken before this policy became active
string message              # what was picked, in words
