// placeholder: tests written by the module's owner
