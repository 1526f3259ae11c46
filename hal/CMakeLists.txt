# Hardware abstraction: one module per subfolder.
rmpwbc_add_module_folders()
