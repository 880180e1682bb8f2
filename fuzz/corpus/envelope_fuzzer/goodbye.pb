"
deadline missed