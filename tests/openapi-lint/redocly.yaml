# Redocly's recommended ruleset, every rule at its default severity.
extends:
  - recommended
