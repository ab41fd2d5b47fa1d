lfc_test(test_command SOURCES test_validator.cpp test_replay_guard.cpp LIBS lfc::command)
