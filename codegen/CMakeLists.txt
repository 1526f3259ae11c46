# The code generator and the robot descriptions. (Filled in by the codegen work, issue 2.)
