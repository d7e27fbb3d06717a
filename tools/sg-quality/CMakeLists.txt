sg_tool(sg-quality SOURCES main.cpp DEPS sg::quality)
