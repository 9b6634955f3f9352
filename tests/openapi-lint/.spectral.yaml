# Spectral's OpenAPI ruleset, every rule at its default severity.
extends: ["spectral:oas"]
