"""The campaign: an ordered list of puzzle levels, their reference solutions, and the player's
progress through them. Headless; the game window reads and records through these modules."""
