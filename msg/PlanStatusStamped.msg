# How one plan for a goal went: the Planner publishes one per plan of its stored goal (latched).
std_msgs/Header header
# The goal the plan was for (a move_base action goal's goal_id.id, or the id the Planner gave a plain goal).
string goal_id
# The PlanStatus name: ok, no_path, start_in_collision, goal_in_collision, timeout, invalid_input.
string status
# Why, for anything but ok.
string message
