# The paper's experiments, one folder each: push_recovery/ (Pat's push-recovery sweep, Table I and Fig. 4),
# self_collision/ (Mini Cheetah's high-speed self-collision comparison, Fig. 5 and 6), faults/ (Pat's fault table).
rmpwbc_add_module_folders()
