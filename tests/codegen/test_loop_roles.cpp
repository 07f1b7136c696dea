// sensed-passive / serial-target tests: filled in next
