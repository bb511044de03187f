//! The NidController FMU: the generic FMI 2.0 layer of the core exports the controller model.
animalopter::export_fmi2!(animalopter::models::Controller);
