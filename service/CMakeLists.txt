# fdi-service: a DDS-free engine (engine/) inside a DDS shell (shell/).
add_subdirectory(engine)
add_subdirectory(shell)
