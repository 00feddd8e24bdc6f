# A scenario with one reference segment: `stride biped identify` needs a references[1] to set.
name: standing_only
duration: 2.0
references:
  - {start: 0.0}
