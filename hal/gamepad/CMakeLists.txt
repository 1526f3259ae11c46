# Gamepad input for teleoperation: evdev devices (or any descriptor of struct input_event records), a checked
# frame stream, the pad's state, and the bounded reader that ties them together.
add_library(rmpwbc_hal_gamepad STATIC input_event_codes.cpp input_event_stream.cpp gamepad_state.cpp evdev_device.cpp
            gamepad_reader.cpp)
add_library(rmpwbc::hal_gamepad ALIAS rmpwbc_hal_gamepad)
target_link_libraries(rmpwbc_hal_gamepad PUBLIC rmpwbc_options)
