# The label of the maneuver the flight simulator is flying, stamped with the simulation time it
# began (flight_sim_bridge, aircraft/maneuver; reliable, transient local: a late subscriber gets
# the current one).

std_msgs/Header header        # stamp: simulation time the maneuver began; frame_id: body frame
string label                  # e.g. "roll 360 deg", "pull-up 4 g", "throttle chop to idle"
