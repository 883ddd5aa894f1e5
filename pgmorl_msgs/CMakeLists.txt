cmake_minimum_required(VERSION 3.10)
project(pgmorl_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs actionlib_msgs)
add_message_files(FILES RunningStats.msg PolicyState.msg ActorPolicy.msg ObjectiveVector.msg ParetoFront.msg
  GenerationStats.msg Snapshot.msg TrajectoryBatch.msg LearnerConfig.msg MetaTask.msg MetaBatch.msg
  TaskTiming.msg ActivePolicy.msg ExtraObservation.msg)
add_service_files(FILES SimInfo.srv SimReset.srv SimStep.srv Rollout.srv Evaluate.srv PickPolicy.srv
  SimClose.srv SetPreference.srv)
add_action_files(FILES Task.action)
generate_messages(DEPENDENCIES std_msgs actionlib_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs actionlib_msgs)
