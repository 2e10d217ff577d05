# A gps fragment with a duplicate key.
gps:
  preset: rtk
  preset: ideal
