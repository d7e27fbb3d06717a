sg_tool(sg-smooth SOURCES main.cpp DEPS sg::smooth sg::io)
