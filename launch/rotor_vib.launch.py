"""Start rotor_vib_node with the packaged parameters.

``ros2 launch rotor_vib_node rotor_vib.launch.py``.

Arguments:
  params_file:=PATH     node parameters (default: <share>/config/rotor_vib_node.yaml)
  use_sim_time:=true    node and recorder follow /clock (a flight simulator running faster or
  slower
                        than real time; the bridge publishes /clock when real_time_factor is not 1)
  record:=true          also start rotor_vib_recorder (bag_path:=NAME, default
  rotor_vib_<date>_<time>) flight:=true          also start flight_sim_bridge: JSBSim flying
  flight_script:=PATH (default
                        <share>/config/flights/default.yaml) at real_time_factor:=1.0

Bridge, node and recorder together, off real time:
  ros2 launch rotor_vib_node rotor_vib.launch.py flight:=true record:=true real_time_factor:=0.5
  use_sim_time:=true
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node

PACKAGE = 'rotor_vib_node'
# how long the flight waits for the node to prepare (a first start compiles for minutes)
FIRST_START_TIMEOUT_S = 1800.0


def generate_launch_description():
    share = get_package_share_directory(PACKAGE)
    params_file = LaunchConfiguration('params_file')
    use_sim_time = LaunchConfiguration('use_sim_time')
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                'params_file',
                default_value=os.path.join(share, 'config', 'rotor_vib_node.yaml'),
                description='node parameters (YAML, ros__parameters)',
            ),
            DeclareLaunchArgument(
                'use_sim_time',
                default_value='false',
                description='node and recorder follow /clock instead of wall time',
            ),
            DeclareLaunchArgument(
                'record', default_value='false', description='also record to a bag'
            ),
            DeclareLaunchArgument(
                'bag_path', default_value='', description='bag folder (default: dated name)'
            ),
            DeclareLaunchArgument(
                'flight',
                default_value='false',
                description='also start flight_sim_bridge (JSBSim)',
            ),
            DeclareLaunchArgument(
                'flight_script',
                default_value=os.path.join(share, 'config', 'flights', 'default.yaml'),
                description='maneuver script the bridge flies',
            ),
            DeclareLaunchArgument(
                'real_time_factor',
                default_value='1.0',
                description='simulated seconds per wall second of the bridge',
            ),
            DeclareLaunchArgument(
                'foxglove',
                default_value='false',
                description='also serve the topics live to Foxglove (rotor_vib_foxglove)',
            ),
            DeclareLaunchArgument(
                'foxglove_host',
                default_value='127.0.0.1',
                description='address the Foxglove WebSocket binds to (127.0.0.1: this machine)',
            ),
            DeclareLaunchArgument(
                'foxglove_port', default_value='8765', description='Foxglove WebSocket port'
            ),
            DeclareLaunchArgument(
                'foxglove_allow_writes',
                default_value='false',
                description='let Foxglove clients call set_faults and set parameters',
            ),
            Node(
                package=PACKAGE,
                executable='rotor_vib_node',
                name='rotor_vib_node',
                output='screen',
                parameters=[params_file, {'use_sim_time': use_sim_time}],
            ),
            Node(
                package=PACKAGE,
                executable='rotor_vib_recorder',
                name='rotor_vib_recorder',
                output='screen',
                parameters=[
                    {'bag_path': LaunchConfiguration('bag_path'), 'use_sim_time': use_sim_time}
                ],
                condition=IfCondition(LaunchConfiguration('record')),
            ),
            Node(
                package=PACKAGE,
                executable='flight_sim_bridge',
                name='flight_sim_bridge',
                output='screen',
                # the flight starts when the node (and the recorder, if recording) subscribe: the
                # bag has it all. The node subscribes once its simulation is prepared: about 6 s,
                # minutes on its first start after an install (it compiles its kernels), so the
                # bridge waits that long (its own default, 10 s, flew past such a node)
                parameters=[
                    {
                        'script': LaunchConfiguration('flight_script'),
                        'real_time_factor': LaunchConfiguration('real_time_factor'),
                        'wait_for_subscribers': PythonExpression(
                            ["2 if '", LaunchConfiguration('record'), "'.lower() == 'true' else 1"]
                        ),
                        'wait_timeout_s': FIRST_START_TIMEOUT_S,
                    }
                ],
                condition=IfCondition(LaunchConfiguration('flight')),
            ),
            Node(
                package=PACKAGE,
                executable='rotor_vib_foxglove',
                name='rotor_vib_foxglove',
                output='screen',
                parameters=[
                    {
                        'host': LaunchConfiguration('foxglove_host'),
                        'port': PythonExpression(['int(', LaunchConfiguration('foxglove_port'),
                                                  ')']),
                        'allow_writes': PythonExpression(
                            ["'", LaunchConfiguration('foxglove_allow_writes'),
                             "'.lower() == 'true'"]
                        ),
                        'use_sim_time': use_sim_time,
                    }
                ],
                condition=IfCondition(LaunchConfiguration('foxglove')),
            ),
        ]
    )
