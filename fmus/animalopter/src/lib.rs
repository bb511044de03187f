//! The Animalopter plant FMU: the generic FMI 2.0 layer of the core exports the plant model.
animalopter::export_fmi2!(animalopter::models::Plant);
