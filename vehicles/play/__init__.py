"""The play controller: what a player's intents do, without pygame."""
