# placeholder: apps land with the io/sim modules
