sg_tool(sg-smooth SOURCES main.cpp model_run.cpp DEPS sg::smooth sg::io)
