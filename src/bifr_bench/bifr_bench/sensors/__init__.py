"""Pure models of the bench's instruments: what each sensor makes of the physical state."""
