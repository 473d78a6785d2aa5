# Host tools: one library per stage of the flow, each in its own folder with its own include/
# and src/, and the `roam` command on top:
#   schema/          roam_schema          model and scene files, JSON and CSV input, atomic output
#   demonstrations/  roam_demonstrations  recorded motions in: LASA .mat (libmatio), CSV
#   learning/        roam_learning        the motion learner (OpenCV core, libsvm) and metrics
#   plot/            roam_plot            pictures of scenes and learned fields (cairo)
#   cli/             roam                 the command: main.cpp and one cmd_<name>.cpp per command
#   python/          roam_python          the Python module `roam` (ROAM_PYTHON; added by the top level,
#                                         after codegen, whose library it links too)
# Unlike the core, host code may allocate and throw: every user-facing error is a
# roam_host::InputError (roam_schema/errors.hpp).
add_subdirectory(schema)
add_subdirectory(demonstrations)
add_subdirectory(learning)
add_subdirectory(plot)
add_subdirectory(cli)
